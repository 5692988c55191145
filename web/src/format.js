// How numbers are written in the tables. Cells keep the full value in data-value.

/** `x` with `decimals` decimals, without a sign on zero; "∞" for null (an infinite value). */
export function fixed(x, decimals = 4) {
  if (x === null) return "∞";
  const text = x.toFixed(decimals);
  return Number(text) === 0 ? text.replace(/^-/, "") : text;
}

/** `x` with `digits` significant digits; "∞" for null. */
export function significant(x, digits = 4) {
  if (x === null) return "∞";
  if (x === 0) return "0";
  const magnitude = Math.abs(x);
  return magnitude >= 1e-3 && magnitude < 1e6 ? String(Number(x.toPrecision(digits))) : x.toExponential(digits - 1);
}

/** Radians as degrees, one decimal. */
export function degrees(radians) {
  return `${fixed((radians * 180) / Math.PI, 1)}°`;
}
