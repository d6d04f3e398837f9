// Writes the npm package `bunny` ({positions, cells}) as a Wavefront OBJ file.
// Usage: node bunny-to-obj.js path/to/bunny/index.js out.obj
const fs = require('fs');
const bunny = require(require('path').resolve(process.argv[2]));
const lines = ['# The Stanford bunny (Stanford 3D Scanning Repository), from the npm package bunny'];
for (const p of bunny.positions) lines.push(`v ${p[0]} ${p[1]} ${p[2]}`);
for (const c of bunny.cells) lines.push(`f ${c[0] + 1} ${c[1] + 1} ${c[2] + 1}`);
fs.writeFileSync(process.argv[3], lines.join('\n') + '\n');
