// RFC 7946 check of a GeoJSON file with @mapbox/geojsonhint (tools/geojsonhint/node_modules):
//   node geojsonhint.js MODULE_DIR FILE.geojson
// Prints every message and exits 1 when there is any. The precision warning (more than 6
// decimals) is off: corridor writes 7 decimals, 1.1 cm, so that waypoints round-trip to 1e-7 deg.
'use strict';
const fs = require('fs');
const path = require('path');
const geojsonhint = require(path.join(process.argv[2], '@mapbox', 'geojsonhint'));
const text = fs.readFileSync(process.argv[3], 'utf8');
const messages = geojsonhint.hint(text, { precisionWarning: false });
for (const m of messages) console.error(`${process.argv[3]}:${m.line || ''}: ${m.message}`);
const features = JSON.parse(text).features.length;
console.log(`geojsonhint: ${features} features, ${messages.length} messages`);
process.exit(messages.length === 0 ? 0 : 1);
