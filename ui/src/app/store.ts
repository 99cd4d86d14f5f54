// A minimal external store: state outside React, components subscribe with useStore.

import { useSyncExternalStore } from 'react';

export class Store<T> {
  private listeners = new Set<() => void>();
  constructor(private state: T) {}

  get(): T {
    return this.state;
  }

  set(next: T | ((s: T) => T)) {
    const value = typeof next === 'function' ? (next as (s: T) => T)(this.state) : next;
    if (value === this.state) return;
    this.state = value;
    for (const l of this.listeners) l();
  }

  update(patch: Partial<T>) {
    this.set({ ...this.state, ...patch });
  }

  subscribe = (listener: () => void) => {
    this.listeners.add(listener);
    return () => this.listeners.delete(listener);
  };
}

export function useStore<T>(store: Store<T>): T {
  return useSyncExternalStore(store.subscribe, () => store.get());
}
