/** The browser's localStorage without its exceptions, for the playground's saved chains and the lessons' progress. */

/** window.localStorage, or null where the browser refuses it (some private modes throw on access). */
export function safeStorage(): Storage | null {
  try { return window.localStorage; } catch { return null; }
}
