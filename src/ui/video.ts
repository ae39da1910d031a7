/**
 * Records what the viewer draws as a WebM video with the browser's MediaRecorder. While it
 * records, the viewer draws at the chosen resolution (whatever the window's size), and each
 * frame is copied, right after it is drawn, onto a 2D canvas of that size — with the HUD's
 * lines written over it when asked — whose `captureStream()` the recorder encodes.
 */
import type { Viewer } from './viewer.ts';

export interface VideoOptions {
  /** Length of the clip (s of wall-clock time: the replay plays in real time). */
  seconds: number;
  width: number;
  height: number;
  /** Lines written in the top-left corner of every frame; none without a HUD. */
  hud?: () => readonly string[];
}

/** Resolutions offered in the page, as width × height. */
export const VIDEO_SIZES: readonly { width: number; height: number }[] = [
  { width: 640, height: 360 },
  { width: 1280, height: 720 },
  { width: 1920, height: 1080 },
];
export const MAX_VIDEO_SECONDS = 120;
/** Frames per second asked of the stream (the replay is drawn at the display's rate). */
const STREAM_FPS = 30;
/** Encoder budget: about 0.1 bit per pixel per frame, plenty for flat-shaded scenes. */
const BITS_PER_PIXEL_FRAME = 0.1;
/** WebM encodings to try, best first. */
const MIME_TYPES = ['video/webm;codecs=vp9', 'video/webm;codecs=vp8', 'video/webm'];

/** Why these options cannot be recorded, or '' when they can. */
export function videoProblem(o: VideoOptions): string {
  if (!(o.seconds > 0 && o.seconds <= MAX_VIDEO_SECONDS)) return `the video length must be more than 0 and at most ${MAX_VIDEO_SECONDS} s; got ${o.seconds}`;
  if (!VIDEO_SIZES.some((s) => s.width === o.width && s.height === o.height)) return `${o.width} × ${o.height} is not one of the video sizes offered`;
  if (typeof MediaRecorder === 'undefined') return 'this browser has no MediaRecorder to record video with';
  if (!MIME_TYPES.some((t) => MediaRecorder.isTypeSupported(t))) return 'this browser cannot record WebM video';
  return '';
}

/** Records `options.seconds` of the viewer's frames; resolves with the WebM file. */
export async function recordVideo(viewer: Viewer, canvas: HTMLCanvasElement, options: VideoOptions): Promise<Blob> {
  const problem = videoProblem(options);
  if (problem) throw new Error(problem);
  const { width, height, hud } = options;
  const frame = document.createElement('canvas');
  frame.width = width;
  frame.height = height;
  const ctx = frame.getContext('2d');
  if (!ctx) throw new Error('the browser gave no 2D canvas to compose the video frames on');
  const mimeType = MIME_TYPES.find((t) => MediaRecorder.isTypeSupported(t))!;
  const stream = frame.captureStream(STREAM_FPS);
  const recorder = new MediaRecorder(stream, { mimeType, videoBitsPerSecond: Math.round(width * height * STREAM_FPS * BITS_PER_PIXEL_FRAME) });
  const chunks: Blob[] = [];
  recorder.ondataavailable = (e) => {
    if (e.data.size > 0) chunks.push(e.data);
  };
  const compose = (): void => {
    ctx.drawImage(canvas, 0, 0, width, height);
    if (hud) drawHud(ctx, hud(), height);
  };
  viewer.setDrawingSize({ width, height });
  viewer.afterRender.add(compose);
  try {
    const stopped = new Promise<void>((resolve, reject) => {
      recorder.onstop = () => resolve();
      recorder.onerror = (e) => reject(new Error(`the video recorder failed: ${(e as ErrorEvent).message ?? 'unknown error'}`));
    });
    recorder.start(1000);
    await new Promise((resolve) => setTimeout(resolve, options.seconds * 1000));
    recorder.stop();
    await stopped;
  } finally {
    viewer.afterRender.delete(compose);
    viewer.setDrawingSize(undefined);
    for (const track of stream.getTracks()) track.stop();
  }
  return new Blob(chunks, { type: 'video/webm' });
}

/** The HUD's lines on a translucent panel, sized to the frame (legible at 360 p and at 1080 p). */
function drawHud(ctx: CanvasRenderingContext2D, lines: readonly string[], height: number): void {
  if (lines.length === 0) return;
  const size = Math.max(12, Math.round(height / 30));
  const pad = Math.round(size / 2);
  ctx.save();
  ctx.font = `${size}px system-ui, sans-serif`;
  ctx.textBaseline = 'top';
  const w = Math.max(...lines.map((l) => ctx.measureText(l).width)) + 2 * pad;
  ctx.fillStyle = 'rgb(255 255 255 / 0.8)';
  ctx.fillRect(pad, pad, w, lines.length * size * 1.3 + pad);
  ctx.fillStyle = '#1d232a';
  lines.forEach((line, i) => ctx.fillText(line, 2 * pad, pad + pad / 2 + i * size * 1.3));
  ctx.restore();
}
