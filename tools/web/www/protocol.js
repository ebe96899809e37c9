// The server's binary messages (tools/web/README.md "Protocol", view_messages.hpp): byte 0 says
// what follows, bytes 1-3 are padding, then little-endian fields.
export const Kind = { MAP: 1, FREE_SPACE: 2, PARTICLES: 3, DEPTH: 4 };

/** Decodes one binary message into a plain object, or null when it is not one we know. */
export function decodeBinary(buffer) {
  const v = new DataView(buffer);
  if (v.byteLength < 4) return null;
  const kind = v.getUint8(0);
  let o = 4;
  const f32 = () => { const x = v.getFloat32(o, true); o += 4; return x; };
  const f64 = () => { const x = v.getFloat64(o, true); o += 8; return x; };
  const u32 = () => { const x = v.getUint32(o, true); o += 4; return x; };
  const u16 = () => { const x = v.getUint16(o, true); o += 2; return x; };
  try {
    if (kind === Kind.MAP) {
      const height = f32();
      const n = u32();
      const segments = new Float32Array(4 * n);
      for (let i = 0; i < 4 * n; ++i) segments[i] = f32();
      return { kind, height, segments };
    }
    if (kind === Kind.FREE_SPACE) {
      const x0 = f32(), y0 = f32(), cell = f32(), w = u32(), h = u32();
      if (o + w * h > v.byteLength) return null;
      return { kind, x0, y0, cell, w, h, grid: new Uint8Array(buffer, o, w * h) };
    }
    if (kind === Kind.PARTICLES) {
      const t = f64(), total = u32(), n = u32();
      const xyyw = new Float32Array(4 * n);  // x, y, yaw, weight per particle
      for (let i = 0; i < 4 * n; ++i) xyyw[i] = f32();
      return { kind, t, total, n, xyyw };
    }
    if (kind === Kind.DEPTH) {
      const t = f64(), w = u16(), h = u16(), dMin = f32(), dMax = f32(), flags = u32();
      const measured = new Uint16Array(w * h);
      for (let i = 0; i < w * h; ++i) measured[i] = u16();
      let simulated = null;
      if (flags & 1) {
        simulated = new Uint16Array(w * h);
        for (let i = 0; i < w * h; ++i) simulated[i] = u16();
      }
      return { kind, t, w, h, dMin, dMax, measured, simulated };
    }
  } catch (e) {
    return null;  // RangeError: shorter than it claims
  }
  return null;
}

/** Names of the raymcl.estimate_t status constants. */
export const STATUS_NAMES = ['INITIALIZING', 'TRACKING', 'UNCERTAIN', 'LOST'];
