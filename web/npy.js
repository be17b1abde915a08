// A small .npy reader: the label lattices froth writes (uint32 [y, x], y = 0 the bottom row; a
// 3D run's [z, y, x], x fastest) and any 2-D or 3-D integer array numpy writes (versions 1–3,
// C or Fortran order).

const DTYPES = {
  u1: [Uint8Array, 1], u2: [Uint16Array, 2], u4: [Uint32Array, 4],
  i1: [Int8Array, 1], i2: [Int16Array, 2], i4: [Int32Array, 4],
  u8: [BigUint64Array, 8], i8: [BigInt64Array, 8],
};

/**
 * Parses `buffer` (an ArrayBuffer) into {width, height, labels: Uint32Array row-major, y = 0
 * first}; a 3-D array (D, H, W) into {width, height, depth, labels} with site (x, y, z) at
 * (z·H + y)·W + x, as froth stores it.
 */
export function parseNpy(buffer) {
  const bytes = new Uint8Array(buffer);
  const magic = [0x93, 0x4e, 0x55, 0x4d, 0x50, 0x59]; // \x93NUMPY
  if (bytes.length < 10 || !magic.every((b, i) => bytes[i] === b)) throw new Error("not a .npy file");
  const major = bytes[6];
  const view = new DataView(buffer);
  const [headerLen, start] = major === 1 ? [view.getUint16(8, true), 10] : [view.getUint32(8, true), 12];
  const header = new TextDecoder("latin1").decode(bytes.subarray(start, start + headerLen));
  const descr = /'descr'\s*:\s*'([<>|=])([a-z])(\d+)'/.exec(header);
  const fortran = /'fortran_order'\s*:\s*True/.test(header);
  const shapeText = /'shape'\s*:\s*\(([^)]*)\)/.exec(header);
  if (!descr || !shapeText) throw new Error("unreadable .npy header");
  const shape = shapeText[1].split(",").map((s) => s.trim()).filter((s) => s).map(Number);
  if (shape.length !== 2 && shape.length !== 3) throw new Error(`expected a 2-D or 3-D array, got shape (${shape})`);
  if (descr[1] === ">" && descr[3] !== "1") throw new Error("big-endian arrays are not supported");
  const kind = DTYPES[descr[2] + descr[3]];
  if (!kind) throw new Error(`dtype ${descr[2]}${descr[3]} is not an integer type`);
  const [Type, size] = kind;
  const [depth, height, width] = shape.length === 3 ? shape : [1, ...shape];
  const n = width * height * depth;
  const offset = start + headerLen;
  if (bytes.length < offset + n * size) throw new Error("the .npy file is cut short");
  // Typed arrays need aligned offsets: copy when the data is not aligned.
  const data = offset % size === 0
    ? new Type(buffer, offset, n)
    : new Type(buffer.slice(offset, offset + n * size));
  let labels;
  if (data instanceof Uint32Array && !fortran) {
    labels = data;
  } else {
    labels = new Uint32Array(n);
    for (let z = 0; z < depth; z++) {
      for (let y = 0; y < height; y++) {
        for (let x = 0; x < width; x++) {
          // Fortran order: the first index fastest, [z, y, x] at z + D·(y + H·x).
          const i = (z * height + y) * width + x;
          const v = fortran ? data[z + depth * (y + height * x)] : data[i];
          labels[i] = Number(v);
        }
      }
    }
  }
  return shape.length === 3 ? { width, height, depth, labels } : { width, height, labels };
}
