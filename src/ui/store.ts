/**
 * The page's state in one small store (zustand's vanilla store in spirit): `get`, `set` with a
 * partial update, `subscribe` to every change. Views read from it; only the session and the
 * page's wiring write to it.
 */
export interface Store<T extends object> {
  get(): T;
  set(patch: Partial<T>): void;
  /** Calls `listener` after every `set`, with the new and the previous state; returns an unsubscribe. */
  subscribe(listener: (state: T, previous: T) => void): () => void;
}

export function createStore<T extends object>(initial: T): Store<T> {
  let state = initial;
  const listeners = new Set<(state: T, previous: T) => void>();
  return {
    get: () => state,
    set(patch) {
      const previous = state;
      state = { ...state, ...patch };
      for (const listener of listeners) listener(state, previous);
    },
    subscribe(listener) {
      listeners.add(listener);
      return () => listeners.delete(listener);
    },
  };
}
