// Prints every point's intensity, return number, number of returns and classification, one
// line a point in file order: for a LAZ file as laz-perf decodes its records (the fields of
// point formats 0 to 5, or of 6 and later), for a PLY file (lsys convert's: binary little
// endian) from its properties intensity, return_number, number_of_returns, classification.
// Usage: node attributes.js FILE.laz|FILE.ply   (laz-perf found through NODE_PATH)
const fs = require('fs');
const { createLazPerf } = require('laz-perf');

const SIZES = { char: 1, uchar: 1, short: 2, ushort: 2, int: 4, uint: 4, float: 4, double: 8 };

function ply(file) {
  const end = file.indexOf('end_header\n') + 'end_header\n'.length;
  const properties = [];
  let count = 0;
  for (const line of file.subarray(0, end).toString('latin1').split('\n')) {
    const w = line.split(' ');
    if (w[0] === 'element' && w[1] === 'vertex') count = Number(w[2]);
    if (w[0] === 'property') properties.push({ type: w[1], name: w[2] });
  }
  const record = properties.reduce((n, p) => n + SIZES[p.type], 0);
  const at = {};
  properties.reduce((n, p) => ((at[p.name] = n), n + SIZES[p.type]), 0);
  const lines = [];
  for (let i = 0; i < count; i++) {
    const v = new DataView(file.buffer, file.byteOffset + end + i * record, record);
    lines.push([v.getUint16(at.intensity, true), v.getUint8(at.return_number),
      v.getUint8(at.number_of_returns), v.getUint8(at.classification)].join(' '));
  }
  return lines;
}

async function laz(file) {
  const lp = await createLazPerf();
  const data = lp._malloc(file.length);
  lp.HEAPU8.set(file, data);
  const reader = new lp.LASZip();
  reader.open(data, file.length);
  const length = reader.getPointLength(), layout14 = reader.getPointFormat() >= 6;
  const point = lp._malloc(length);
  const lines = [];
  for (let i = 0, n = reader.getCount(); i < n; i++) {
    reader.getPoint(point);
    const v = new DataView(lp.HEAPU8.buffer, point, length), b = v.getUint8(14);
    lines.push((layout14
      ? [v.getUint16(12, true), b & 15, b >> 4, v.getUint8(16)]
      : [v.getUint16(12, true), b & 7, (b >> 3) & 7, v.getUint8(15) & 31]).join(' '));
  }
  reader.delete();
  return lines;
}

(async () => {
  const path = process.argv[2], file = fs.readFileSync(path);
  const lines = path.endsWith('.ply') ? ply(file) : await laz(file);
  for (let i = 0; i < lines.length; i += 65536)
    process.stdout.write(lines.slice(i, i + 65536).join('\n') + '\n');
})();
