// Undo and redo: every version of the document as it was (edits never change a document in place,
// so keeping them costs only what changed). Edits that continue one another (typing in a field,
// dragging a node) merge into one step when they carry the same `group` within `mergeWithinMs`.

export interface History<T> {
  past: T[];
  present: T;
  future: T[];
  /** the group of the last step and when it was made */
  lastGroup?: string;
  lastTime?: number;
}

export const HISTORY_LIMIT = 200;

export function startHistory<T>(present: T): History<T> {
  return { past: [], present, future: [] };
}

export function push<T>(h: History<T>, next: T, group?: string, now = Date.now(), mergeWithinMs = 1000): History<T> {
  if (next === h.present) return h;
  const merge = group !== undefined && group === h.lastGroup && h.lastTime !== undefined && now - h.lastTime < mergeWithinMs;
  const past = merge ? h.past : [...h.past, h.present].slice(-HISTORY_LIMIT);
  return { past, present: next, future: [], lastGroup: group, lastTime: now };
}

export function undo<T>(h: History<T>): History<T> {
  if (h.past.length === 0) return h;
  const previous = h.past[h.past.length - 1];
  return { past: h.past.slice(0, -1), present: previous, future: [h.present, ...h.future] };
}

export function redo<T>(h: History<T>): History<T> {
  if (h.future.length === 0) return h;
  const [next, ...rest] = h.future;
  return { past: [...h.past, h.present], present: next, future: rest };
}

export function canUndo<T>(h: History<T>): boolean {
  return h.past.length > 0;
}

export function canRedo<T>(h: History<T>): boolean {
  return h.future.length > 0;
}
