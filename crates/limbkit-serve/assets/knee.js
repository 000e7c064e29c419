// Knee study page: a built-in gait or an uploaded recording, body mass, motor and walk →
// POST /api/v1/knee/study?files=1 (the document of `limbkit knee study --format json`; the
// recording travels as base64 in "$files" and stays in the server's memory) → the verdict with
// its evidence, the margins, plots, and the report and CAD files of the run.
import { api, fmt, el, kvTable, showError, header, runFiles, fileUrl, fileToBase64, linePlot, svgEl, MOTORS, DEG } from '/assets/common.js';

header('/knee');
const $ = id => document.getElementById(id);
for (const m of MOTORS) $('motors').append(el('option', { value: m }));
let controller = null, defaults = null;

/** `key = value` pairs (TOML-like, `;` or new lines between them) → an object. */
function options(text) {
  const out = {};
  for (const part of text.split(/[;\n]/).map(s => s.trim()).filter(Boolean)) {
    const i = part.indexOf('=');
    if (i < 0) throw new Error(`gait option "${part}": write key = value`);
    const k = part.slice(0, i).trim(), raw = part.slice(i + 1).trim();
    let v;
    try { v = JSON.parse(raw); } catch { v = raw.replace(/^'(.*)'$/, '$1'); }
    out[k] = v;
  }
  return out;
}

/** The request body: the built-in study (GET …/default) with this page's changes; a body is a
 *  whole study file, so the page edits the default rather than sending a patch. */
async function body() {
  const b = structuredClone(defaults);
  const src = $('builtin').value;
  if (src === 'upload') {
    const f = $('file').files[0];
    if (!f) throw new Error('choose a recording to upload, or a built-in gait');
    b.gait = { file: f.name, ...options($('gait-extra').value) };
    b['$files'] = { [f.name]: await fileToBase64(f) };
  } else if (src !== 'horst2019-s01' || $('gait-extra').value.trim()) {
    b.gait = { builtin: src, ...options($('gait-extra').value) };
  }
  if ($('body_mass').value.trim()) b.demand.body_mass = $('body_mass').value.trim();
  if ($('motor').value.trim()) b.motor = { catalog: $('motor').value.trim() };
  if ($('walk').value.trim()) b.drive.walk = $('walk').value.trim();
  return b;
}

$('file').addEventListener('change', () => { if ($('file').files.length) $('builtin').value = 'upload'; });
$('cancel').addEventListener('click', () => controller?.abort());
$('run').addEventListener('click', () => run().catch(e => { showError($('error'), String(e.message ?? e)); busy(false); }));

function busy(on) {
  $('run').disabled = on; $('cancel').disabled = !on;
  if (on) { $('status').className = 'banner'; $('status').textContent = 'running the knee study… (synthesis, cycloid, drive, thermal)'; }
}

async function run() {
  showError($('error'), '');
  const b = await body();
  busy(true);
  controller = new AbortController();
  const t0 = performance.now();
  let r;
  try {
    r = await api('/api/v1/knee/study', b, { files: true, signal: controller.signal });
  } catch (e) {
    busy(false);
    if (e.name === 'AbortError') { $('status').className = 'banner warn'; $('status').textContent = 'cancelled'; return; }
    throw e;
  }
  busy(false);
  $('elapsed').textContent = `run took ${fmt((performance.now() - t0) / 1000, 's', 3)}`;
  if (!r.ok) {
    showError($('error'), r.json.error);
    $('status').className = 'banner bad'; $('status').textContent = r.status === 503 ? 'busy' : 'the study did not run: see the message';
    return;
  }
  render(r.json);
  await downloads(r.run);
  document.body.dataset.done = '1';
}

function render(d) {
  const v = d.design.verdict;
  $('status').className = `banner ${v.can_walk ? 'ok' : 'bad'}`;
  $('status').textContent = v.summary;
  const env = d.drive.envelope.map(e => [
    `${e.name} (${e.status})`,
    e.limit === null || e.limit === undefined ? '—' : `limit ${fmt(e.limit, e.unit)}; worst ${fmt(e.worst?.value, e.unit)} at ${fmt(e.worst?.phase_pct, '%', 3)}; margin ${fmt(e.worst?.margin, e.unit)}`,
    e.status === 'passed' ? 'ok' : 'bad',
  ]);
  const phases = d.design.check.phases.map(p => [
    `torque: ${p.name} (${fmt(p.start_pct, '%', 3)}–${fmt(p.end_pct, '%', 3)})`,
    `demand ${fmt(p.peak_demand_n_m, 'N·m')}, capability ${fmt(p.min_capability_n_m, 'N·m')}, margin ${fmt(p.min_margin_n_m, 'N·m')}`,
    p.ok ? 'ok' : 'bad',
  ]);
  const th = d.drive.thermal, en = d.drive.energy;
  const node = $('verdict');
  node.replaceChildren();
  if (v.failed?.length) node.append(el('p', { class: 'bad' }, `failed: ${v.failed.map(x => typeof x === 'string' ? x : JSON.stringify(x)).join('; ')}`));
  if (v.not_checked?.length) node.append(el('p', { class: 'warn' }, `not checked: ${v.not_checked.map(x => typeof x === 'string' ? x : JSON.stringify(x)).join('; ')}`));
  const t = el('div');
  node.append(t);
  kvTable(t, [
    ...env, ...phases,
    [`winding temperature over ${fmt(th.walk_min, 'min', 3)} (${th.status})`, `max ${fmt(th.winding_max_c, '°C')}, limit ${fmt(th.limit_c, '°C')}${th.minutes_to_limit ? `, reached after ${fmt(th.minutes_to_limit, 'min', 3)}` : ''}`, th.status === 'passed' ? 'ok' : 'bad'],
    ['battery energy per stride', `${fmt(en.battery_with_regen_j, 'J')} (without regeneration ${fmt(en.battery_without_regen_j, 'J')})`],
    ['strides per charge', `${fmt(en.strides_per_charge, '', 4)} (without regeneration ${fmt(en.strides_per_charge_without_regen, '', 4)})`],
  ]);
  const g = d.design.design, L = g.linkage;
  kvTable($('design'), [
    ['motor', d.drive.motor.name],
    ['four-bar r1, r2, r3, rb', [L.r1_mm, L.r2_mm, L.r3_mm, L.rb_mm].map(x => fmt(x, 'mm')).join(', ')],
    ['θ0', fmt(L.theta0_rad * DEG, 'deg')],
    ['Grashof class', g.grashof_class],
    ['knee error (RMS / max)', `${fmt(g.rms_error_deg, 'deg')} / ${fmt(g.max_error_deg, 'deg')}`],
    ['worst transmission angle μ', fmt(g.mu_worst_deg, 'deg')],
    ['objective', fmt(g.objective, g.objective_unit)],
    ['motor-to-crank ratio', fmt(d.drive.motor_to_crank_ratio, ':1')],
  ]);
  plots(d);
}

function plot(title, spec) {
  const svg = svgEl('svg', {});
  $('plots').append(el('div', {}, el('h3', {}, title), svg));
  linePlot(svg, spec);
}

function plots(d) {
  $('plots').replaceChildren();
  const c = d.drive.cycle, pct = c.map(p => p.phase_pct);
  plot('Knee angle over the gait cycle', {
    series: [{ x: pct, y: c.map(p => p.knee_target_deg), label: 'gait target (deg)', color: '#1b7f3b', dash: '5 3' },
      { x: pct, y: c.map(p => p.knee_deg), label: 'linkage (deg)' }],
    xlabel: 'gait cycle (%)', ylabel: 'knee angle (deg)', xmin: 0, xmax: 100,
  });
  plot('Motor current over the gait cycle', {
    series: [{ x: pct, y: c.map(p => p.current_a), label: 'current (A)' }],
    xlabel: 'gait cycle (%)', ylabel: 'current (A)', xmin: 0, xmax: 100,
  });
  const s = d.drive.thermal.series ?? [];
  if (s.length) plot('Winding temperature over the walk', {
    series: [{ x: s.map(p => p.time_s / 60), y: s.map(p => p.winding_c), label: 'winding (°C)', color: '#b3261e' }],
    hlines: [{ y: d.drive.thermal.limit_c, label: `limit ${fmt(d.drive.thermal.limit_c, '°C')}` }],
    xlabel: 'walk (min)', ylabel: 'temperature (°C)',
  });
}

async function downloads(id) {
  const node = $('downloads');
  if (!id) { node.textContent = 'no files kept (the server keeps a run\'s files only while it has room)'; return; }
  const names = await runFiles(id);
  node.replaceChildren(...names.filter(n => /\.(html|dxf|stl|svg|csv|json)$/.test(n)).map(n =>
    el('a', { href: fileUrl(id, n), target: n.endsWith('.html') ? '_blank' : null, download: n.endsWith('.html') ? null : n.split('/').pop(), 'data-name': n }, n)));
  const pngs = names.filter(n => n.endsWith('.png') && !n.includes('/'));
  for (const n of pngs) $('plots').append(el('div', {}, el('h3', {}, n), el('img', { class: 'plot', src: fileUrl(id, n), alt: n })));
}

async function init() {
  defaults = await (await fetch('/api/v1/knee/study/default')).json();
  $('body_mass').placeholder = defaults.demand.body_mass;
  $('motor').placeholder = defaults.motor.catalog ?? '';
  $('walk').placeholder = defaults.drive.walk;
  document.body.dataset.ready = '1';
}
init().catch(e => showError($('error'), String(e)));
