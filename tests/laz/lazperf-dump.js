// Decodes a LAZ file with laz-perf (LASzip compiled to WebAssembly) and prints every point in
// file order, as `lsys convert FILE.laz -o OUT.xyz` does: x y z in the file's units to the
// micrometre, then r g b in 0..255 for the point formats with colour (16-bit, or 8-bit when
// none is above 255). With --hex, each point's record bytes in hex instead.
// Usage: node lazperf-dump.js [--hex] FILE.laz   (laz-perf found through NODE_PATH)
const fs = require('fs');
const { createLazPerf } = require('laz-perf');

(async () => {
  const lp = await createLazPerf();
  const hex = process.argv[2] === '--hex';
  const file = fs.readFileSync(process.argv[hex ? 3 : 2]);
  const header = new DataView(file.buffer, file.byteOffset, 227);
  const scale = [0, 1, 2].map((i) => header.getFloat64(131 + 8 * i, true));
  const offset = [0, 1, 2].map((i) => header.getFloat64(155 + 8 * i, true));
  const data = lp._malloc(file.length);
  lp.HEAPU8.set(file, data);
  const laz = new lp.LASZip();
  laz.open(data, file.length);
  const count = laz.getCount(), length = laz.getPointLength(), format = laz.getPointFormat();
  const colour = { 2: 20, 3: 28, 7: 30, 8: 30 }[format];
  const point = lp._malloc(length);
  const lines = [], colours = [];
  for (let i = 0; i < count; i++) {
    laz.getPoint(point);
    const v = new DataView(lp.HEAPU8.buffer, point, length);
    if (hex) {
      lines.push(Buffer.from(lp.HEAPU8.subarray(point, point + length)).toString('hex'));
      continue;
    }
    lines.push([0, 1, 2].map((k) => (v.getInt32(4 * k, true) * scale[k] + offset[k]).toFixed(6)).join(' '));
    if (colour !== undefined) for (let k = 0; k < 3; k++) colours.push(v.getUint16(colour + 2 * k, true));
  }
  // 16-bit colours, unless none is above 255 (as lsys reads them).
  const full = colours.some((x) => x > 255) ? 65535 : 255;
  for (let i = 0; i < count; i += 65536) {
    const block = [];
    for (let j = i; j < Math.min(count, i + 65536); j++) {
      let line = lines[j];
      if (colour !== undefined && !hex)
        line += ' ' + [0, 1, 2].map((k) => Math.round((colours[3 * j + k] / full) * 255)).join(' ');
      block.push(line);
    }
    process.stdout.write(block.join('\n') + '\n');
  }
  laz.delete();
})();
