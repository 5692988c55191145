// The viewer's JSON API (spec/CONVENTIONS.md §12): every number the page shows comes from
// these calls; the page computes none of them.

/** An error answered by the API: `code` is a stable code of spec/CONVENTIONS.md §9 or §12. */
export class ApiError extends Error {
  constructor(code, message) {
    super(message);
    this.code = code;
  }
}

/** GET `path` with the query `params` (an object; undefined values left out): the parsed
 * JSON and the server's own time in ms (its Server-Timing header), or an ApiError. */
export async function get(path, params = {}) {
  const query = new URLSearchParams();
  for (const [name, value] of Object.entries(params)) {
    if (value !== undefined) query.set(name, value);
  }
  const url = query.size ? `${path}?${query}` : path;
  let response;
  try {
    response = await fetch(url, { cache: "no-store" });
  } catch (error) {
    throw new ApiError("io_error", `the viewer's server does not answer (${error.message}); is diffkin view still running?`);
  }
  const body = await response.json();
  if (!response.ok) throw new ApiError(body.error?.code ?? "bad_request", body.error?.message ?? response.statusText);
  const timing = /dur=([0-9.]+)/.exec(response.headers.get("Server-Timing") ?? "");
  return { body, serverMs: timing ? Number(timing[1]) : null };
}

/** q as the API takes it: comma-separated shortest round-trip decimals. */
export function qText(q) {
  return Array.from(q, (x) => String(x)).join(",");
}
