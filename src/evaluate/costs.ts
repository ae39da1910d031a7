/**
 * What each genome of a run cost to evaluate (physics steps), remembered so that its children
 * can be scheduled by it. A generation's episodes differ a hundredfold in length (most end at a
 * fall within a second, a few walk the whole episode), and a child costs about what its parent
 * did. A pool that starts the costliest first leaves no long episode for the end of a
 * generation, when the other workers would idle. It is only a hint: results never depend on it.
 */
export class CostMemory {
  private costs = new Map<number, number>();

  /** Records the physics steps each genome's evaluation took (NaN: it failed, and is not recorded). */
  record(genomes: readonly Float32Array[], steps: readonly number[]): void {
    genomes.forEach((g, i) => {
      if (Number.isFinite(steps[i])) this.costs.set(genomeKey(g), steps[i]);
    });
  }

  /** The expected cost of `genome`: its own, else its parent's, else undefined. */
  hint(genome: Float32Array, parent?: Float32Array): number | undefined {
    return this.costs.get(genomeKey(genome)) ?? (parent ? this.costs.get(genomeKey(parent)) : undefined);
  }

  /** Forgets every genome but these (the population), so the memory stays a population's size. */
  retain(genomes: readonly Float32Array[]): void {
    const kept = new Map<number, number>();
    for (const g of genomes) {
      const key = genomeKey(g);
      const cost = this.costs.get(key);
      if (cost !== undefined) kept.set(key, cost);
    }
    this.costs = kept;
  }
}

/**
 * A 32-bit key of a genome's bits (FNV-1a over its words). The ES copies genomes between its
 * states, so identity cannot key them; a collision only misplaces a hint.
 */
export function genomeKey(genome: Float32Array): number {
  const words = new Uint32Array(genome.buffer, genome.byteOffset, genome.length);
  let h = 0x811c9dc5;
  for (let i = 0; i < words.length; i++) h = Math.imul(h ^ words[i], 0x01000193);
  return h >>> 0;
}
