// Bounded load test of POST /api/v1/fourbar/analyze on loopback: C concurrent clients (each a
// loop of sequential keep-alive requests) for D seconds; prints requests, errors, throughput
// and latency percentiles. Not part of CI (it runs longer than a test should).
//   node load.mjs URL [CLIENTS=50] [SECONDS=10]
const [url, clients = '50', seconds = '10'] = process.argv.slice(2);
if (!url) { console.error('usage: node load.mjs URL [CLIENTS] [SECONDS]'); process.exit(2); }
const C = Number(clients), D = Number(seconds) * 1000;
// The four-bar page's request on the default linkage (seed 000 Table 5): 50 crank angles.
const body = JSON.stringify({
  theta1: Array.from({ length: 50 }, (_, k) => `${(360 * k / 50).toFixed(4)} deg`),
});
const lat = [];
let errors = 0, statuses = {};
const end = performance.now() + D;
async function client() {
  while (performance.now() < end) {
    const t0 = performance.now();
    try {
      const r = await fetch(`${url}/api/v1/fourbar/analyze`, { method: 'POST', headers: { 'content-type': 'application/json' }, body });
      await r.arrayBuffer();
      statuses[r.status] = (statuses[r.status] ?? 0) + 1;
      if (r.status !== 200) errors++;
    } catch (e) {
      errors++;
      statuses[e.cause?.code ?? 'network'] = (statuses[e.cause?.code ?? 'network'] ?? 0) + 1;
    }
    lat.push(performance.now() - t0);
  }
}
const t0 = performance.now();
await Promise.all(Array.from({ length: C }, client));
const wall = (performance.now() - t0) / 1000;
lat.sort((a, b) => a - b);
const q = p => lat[Math.min(lat.length - 1, Math.floor(p * lat.length))];
const result = {
  clients: C, seconds: wall, requests: lat.length, errors, statuses,
  throughput_per_s: lat.length / wall,
  latency_ms: { p50: q(0.5), p90: q(0.9), p99: q(0.99), max: lat[lat.length - 1] },
};
console.log(JSON.stringify(result, null, 2));
process.exit(errors === 0 ? 0 : 1);
