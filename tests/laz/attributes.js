// Prints every point's intensity, return number, number of returns and classification, one
// line a point in file order, from a LAS file's records as they lie (point formats 0 to 5) or,
// for a LAZ file, as laz-perf decodes them.
// Usage: node attributes.js FILE.las|FILE.laz   (laz-perf found through NODE_PATH)
const fs = require('fs');
const { createLazPerf } = require('laz-perf');

const line = (v) =>
  [v.getUint16(12, true), v.getUint8(14) & 7, (v.getUint8(14) >> 3) & 7, v.getUint8(15) & 31].join(' ');

(async () => {
  const file = fs.readFileSync(process.argv[2]);
  const header = new DataView(file.buffer, file.byteOffset, 227);
  const lines = [];
  if ((header.getUint8(104) & 0x80) === 0) {
    const start = header.getUint32(96, true), length = header.getUint16(105, true);
    const count = header.getUint32(107, true);
    for (let i = 0; i < count; i++)
      lines.push(line(new DataView(file.buffer, file.byteOffset + start + i * length, length)));
  } else {
    const lp = await createLazPerf();
    const data = lp._malloc(file.length);
    lp.HEAPU8.set(file, data);
    const laz = new lp.LASZip();
    laz.open(data, file.length);
    const length = laz.getPointLength();
    const point = lp._malloc(length);
    for (let i = 0, n = laz.getCount(); i < n; i++) {
      laz.getPoint(point);
      lines.push(line(new DataView(lp.HEAPU8.buffer, point, length)));
    }
    laz.delete();
  }
  for (let i = 0; i < lines.length; i += 65536)
    process.stdout.write(lines.slice(i, i + 65536).join('\n') + '\n');
})();
