// Cycloid disc page: parameters → POST /api/v1/cycloid/design (the document of
// `limbkit cycloid design --format json`, with the profile points) → findings with their
// suggested fixes as one-click changes, the profile drawn, and for a valid disc the library's
// own drawing (disc.svg) and its DXF/STL/SVG files.
import { api, fmt, el, svgEl, kvTable, urlState, showError, header, runFiles, fileUrl } from '/assets/common.js';

header('/cycloid');
const $ = id => document.getElementById(id);
// Study-file keys (the flags of `limbkit cycloid design`), each with the unit it takes.
const FIELDS = [
  ['lobes', 'lobes n', 'count'], ['pin_circle_diameter', 'pin circle ⌀', 'mm'], ['eccentricity', 'eccentricity e', 'mm'],
  ['pin_radius', 'ring pin radius', 'mm'], ['thickness', 'thickness', 'mm'], ['output_pins', 'output pins', 'count'],
  ['output_pin_radius', 'output pin radius', 'mm'], ['output_hole_circle_diameter', 'hole circle ⌀', 'mm'],
  ['bore_diameter', 'bore ⌀', 'mm'], ['min_web', 'minimum web', 'mm'],
];
const POINTS = 720;
let disc = {}; // the built-in study's [disc] table (Table 4), for the placeholders
let state = urlState.read(Object.fromEntries(FIELDS.map(([k]) => [k, ''])));

for (const [key, label, unit] of FIELDS) {
  const input = el('input', { type: 'text', id: `f-${key}`, name: key, placeholder: unit === 'count' ? 'study value' : `study value (${unit})` });
  input.value = state[key];
  input.addEventListener('change', () => { state[key] = input.value.trim(); run(); });
  $('params').append(el('label', { class: 'row' }, label, input, el('span', { class: 'unit' }, unit === 'count' ? '' : unit)));
}
$('params').addEventListener('submit', e => { e.preventDefault(); run(); });
$('run').addEventListener('click', () => run());
$('reset').addEventListener('click', () => { for (const [k] of FIELDS) { state[k] = ''; $(`f-${k}`).value = ''; } run(); });

/** The request body: the fields that are set (counts as numbers), and the profile points. */
function body() {
  const b = { points: POINTS };
  for (const [k, , unit] of FIELDS) {
    const v = state[k];
    if (v === '') continue;
    b[k] = unit === 'count' && /^\d+$/.test(v) ? Number(v) : v;
  }
  return b;
}

async function run() {
  urlState.write(state);
  $('status').className = 'banner'; $('status').textContent = 'designing…';
  // Files only for a valid disc (the library exports no invalid one): a second request then.
  let r = await api('/api/v1/cycloid/design', body());
  if (r.ok && r.json.valid) r = await api('/api/v1/cycloid/design', body(), { files: true });
  if (!r.ok) {
    showError($('error'), r.json.error);
    $('status').className = 'banner bad'; $('status').textContent = 'not a disc: see the message';
    $('findings').replaceChildren(); $('figures').replaceChildren(); $('disc').replaceChildren();
    $('downloads').textContent = '—';
    document.body.dataset.ready = '1';
    return;
  }
  showError($('error'), '');
  const d = r.json;
  const errors = d.findings.filter(f => f.severity === 'error').length;
  $('status').className = `banner ${d.valid ? 'ok' : 'bad'}`;
  $('status').textContent = d.valid
    ? `valid disc${d.findings.length ? ` (${d.findings.length} warning${d.findings.length > 1 ? 's' : ''})` : ''}`
    : `invalid disc: ${errors} error finding${errors > 1 ? 's' : ''} (export blocked)`;
  kvTable($('figures'), [
    ['K1 = e·N/R', fmt(d.k1, '', 4), d.k1 < 1 ? 'ok' : 'bad'],
    ['ρ_min (closed form)', fmt(d.rho_min_mm, 'mm', 4)],
    ['ratio ω_in/ω_out', fmt(d.ratio, '', 4)],
    ['output hole ⌀ d_h', fmt(d.output_hole_diameter_mm, 'mm', 4)],
  ]);
  renderFindings(d.findings);
  drawProfile(d);
  await downloads(r.run, d.valid);
  document.body.dataset.ready = '1';
}

function renderFindings(findings) {
  const ul = $('findings');
  if (!findings.length) { ul.replaceChildren(el('li', { class: 'ok' }, 'no findings')); return; }
  ul.replaceChildren(...findings.map(f => el('li', { 'data-code': f.code, class: f.severity === 'error' ? 'bad' : 'warn' },
    el('strong', {}, `${f.severity} ${f.code}: `), f.message, ' ',
    f.suggested ? el('button', {
      type: 'button', class: 'fix', 'data-code': f.code,
      onclick: () => { state[f.parameter] = f.suggested; const i = $(`f-${f.parameter}`); if (i) i.value = f.suggested; run(); },
    }, `set ${f.parameter} = ${f.suggested}`) : null)));
}

function drawProfile(d) {
  const svg = $('disc');
  svg.removeAttribute('hidden');
  $('disc-img').hidden = true;
  svg.replaceChildren();
  const pts = d.profile ?? [];
  if (!pts.length) return;
  const R = Math.max(...pts.map(p => Math.hypot(p[1], p[2]))) * 1.3;
  svg.setAttribute('viewBox', `${-R} ${-R} ${2 * R} ${2 * R}`);
  const w = R / 200;
  svgEl('path', { id: 'profile', d: 'M' + pts.map(p => `${p[1].toFixed(4)},${(-p[2]).toFixed(4)}`).join('L') + 'Z', fill: d.valid ? '#e8f0fa' : '#fbe7e6', stroke: d.valid ? '#1f6fb2' : '#b3261e', 'stroke-width': 1.5 * w }, svg);
  svgEl('circle', { cx: 0, cy: 0, r: 2 * w, fill: '#17324d' }, svg);
  const t = svgEl('text', { x: -R + 8 * w, y: -R + 16 * w, style: `font-size:${7 * w}px` }, svg);
  t.textContent = `profile of Eqs 1–3, ${pts.length} points (mm)${d.valid ? '' : ': INVALID, not exported; the ring pins and output holes are drawn for a valid disc'}`;
}

async function downloads(id, valid) {
  const node = $('downloads');
  if (!id || !valid) { node.textContent = valid ? 'no files' : 'an invalid disc is not exported: apply the fixes first'; return; }
  const names = await runFiles(id);
  const want = ['disc.dxf', 'disc.stl', 'disc.svg', 'disc.png', 'profile.csv', 'design.json', 'report.html'];
  node.replaceChildren(...want.filter(n => names.includes(n)).map(n => el('a', { href: fileUrl(id, n), download: n.endsWith('.html') ? null : n, target: n.endsWith('.html') ? '_blank' : null, id: `dl-${n.replace('.', '-')}` }, n)));
  if (names.includes('disc.svg')) {
    // the library's own drawing: profile, ring pins, output holes, bore
    $('disc-img').src = fileUrl(id, 'disc.svg');
    $('disc-img').hidden = false;
    $('disc').setAttribute('hidden', '');
  }
}

async function init() {
  disc = (await (await fetch('/api/v1/cycloid/design/default')).json()).disc ?? {};
  for (const [k] of FIELDS) if (disc[k] !== undefined) $(`f-${k}`).placeholder = `${disc[k]} (Table 4)`;
  await run();
}
init().catch(e => showError($('error'), String(e)));
