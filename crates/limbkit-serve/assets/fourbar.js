// Four-bar knee page: the dimensions go to POST /api/v1/fourbar/analyze (the same document as
// `limbkit fourbar analyze --format json`); the page draws the poses it answers. Joint
// positions follow the library's conventions: O at the origin, A = r1·(cos θ1, sin θ1),
// C = rb·(cos θ0, sin θ0), B = A + r2·(cos θ2, sin θ2) (mm, y up).
import { api, fmt, DEG, el, svgEl, kvTable, urlState, linePlot, showError, header } from '/assets/common.js';

header('/fourbar');
const N = 50; // poses per gait cycle (2 % steps)
const DIMS = [['r1', 'crank r1'], ['r2', 'coupler r2'], ['r3', 'rocker r3'], ['rb', 'ground rb']];
const $ = id => document.getElementById(id);

let state, analysis = null, target = null, pose = 0, playing = true, inFlight = false, pending = null;

function numberRow(key, label, min, max, step, unit) {
  const range = el('input', { type: 'range', id: `${key}-range`, min, max, step });
  const box = el('input', { type: 'number', id: key, min, max, step });
  const row = el('label', { class: 'row' }, label, range, el('span', {}, box, el('span', { class: 'unit' }, ` ${unit}`)));
  const set = v => { range.value = v; box.value = v; };
  range.addEventListener('input', () => { box.value = range.value; changed(key, range.value); });
  box.addEventListener('change', () => { range.value = box.value; changed(key, box.value); });
  return { row, set };
}

const controls = {};
for (const [k, label] of DIMS) {
  controls[k] = numberRow(k, label, 2, 120, 0.1, 'mm');
  $('dims').append(controls[k].row);
}
controls.theta0 = numberRow('theta0', 'ground θ0', -180, 180, 0.1, 'deg');
$('dims').append(controls.theta0.row);

function changed(key, value) {
  state[key] = value;
  urlState.write(state);
  request(performance.now());
}

for (const k of ['branch', 'knee_link', 'knee_flexion']) $(k).addEventListener('change', () => changed(k, $(k).value));
$('phase-range').addEventListener('input', () => { $('phase').value = $('phase-range').value; changed('phase', $('phase-range').value); });
$('phase').addEventListener('change', () => { $('phase-range').value = $('phase').value; changed('phase', $('phase').value); });
$('cycle').addEventListener('input', () => { pose = Number($('cycle').value); drawPose(); });
$('play').addEventListener('click', () => { playing = !playing; state.play = playing ? '1' : '0'; urlState.write(state); $('play').textContent = playing ? 'pause' : 'play'; });

/** The request body: the CLI's flags as fields, every quantity with its unit. */
export function body(s) {
  const theta1 = Array.from({ length: N }, (_, k) => `${(Number(s.phase) + 360 * k / N).toFixed(4)} deg`);
  return {
    r1: `${s.r1} mm`, r2: `${s.r2} mm`, r3: `${s.r3} mm`, rb: `${s.rb} mm`, theta0: `${s.theta0} deg`,
    branch: s.branch, knee_link: s.knee_link, knee_flexion: s.knee_flexion, theta1,
  };
}

async function request(t0) {
  if (inFlight) { pending = t0; return; } // latest wins; one request at a time
  inFlight = true;
  try {
    const r = await api('/api/v1/fourbar/analyze', body(state));
    if (r.ok) { analysis = r.json; showError($('error'), ''); }
    else { analysis = null; showError($('error'), r.json.error); }
    drawAll();
    const ms = performance.now() - t0;
    window.__redrawMs = ms;
    $('redraw-ms').textContent = fmt(ms, 'ms', 3);
  } finally {
    inFlight = false;
    if (pending !== null) { const t = pending; pending = null; request(t); }
  }
}

function joints(a, p) {
  const L = a.linkage;
  const O = [0, 0], C = [L.rb_mm * Math.cos(L.theta0_rad), L.rb_mm * Math.sin(L.theta0_rad)];
  const A = [L.r1_mm * Math.cos(p.theta1), L.r1_mm * Math.sin(p.theta1)];
  if (!p.assembled) return { O, A, C, B: null };
  const B = [A[0] + L.r2_mm * Math.cos(p.theta2), A[1] + L.r2_mm * Math.sin(p.theta2)];
  return { O, A, B, C };
}

function drawAll() {
  const status = $('status');
  if (!analysis) {
    status.className = 'banner bad';
    status.textContent = 'invalid linkage: nothing drawn (see the message)';
    $('linkage').replaceChildren();
    $('summary').replaceChildren();
    for (const id of ['plot-knee', 'plot-mu', 'plot-tr']) $(id).replaceChildren();
    $('knee-angle').textContent = '—';
    return;
  }
  const a = analysis;
  const assembled = a.poses.filter(p => p.assembled).length;
  const low = a.poses.filter(p => p.low_transmission).length;
  if (assembled < a.poses.length) {
    status.className = 'banner warn';
    status.textContent = `does not assemble at ${a.poses.length - assembled} of ${a.poses.length} crank angles of the cycle (${a.grashof.class}): the crank cannot turn at constant speed`;
  } else if (low > 0) {
    status.className = 'banner warn';
    status.textContent = `assembles over the whole cycle; μ below ${fmt(a.mu_limit_rad * DEG, 'deg', 3)} at ${low} of ${a.poses.length} poses`;
  } else {
    status.className = 'banner ok';
    status.textContent = `assembles over the whole cycle, μ within limits (${a.grashof.class})`;
  }
  const ranges = a.ranges;
  kvTable($('summary'), [
    ['Grashof class', a.grashof.class],
    ['s + l, p + q', `${fmt(a.grashof.s_plus_l_mm, 'mm')}, ${fmt(a.grashof.p_plus_q_mm, 'mm')}`],
    ['knee angle range', ranges.knee_angle.map(s => `${fmt(s.min_rad * DEG, 'deg', 3)} … ${fmt(s.max_rad * DEG, 'deg', 3)} (${fmt(s.range_deg, 'deg', 3)})`).join('; ') || '—'],
    ['μ range', `${fmt(ranges.mu_min_rad * DEG, 'deg', 3)} … ${fmt(ranges.mu_max_rad * DEG, 'deg', 3)}`, ranges.mu_min_rad < a.mu_limit_rad ? 'bad' : 'ok'],
    ['μ limit', fmt(a.mu_limit_rad * DEG, 'deg', 3)],
    ['efficiency η', fmt(a.efficiency * 100, '%', 3)],
    ['loop residual', fmt(a.max_loop_residual_mm, 'mm', 2)],
  ]);
  drawPlots();
  drawPose();
}

function drawPlots() {
  const a = analysis;
  const pct = a.poses.map((_, k) => 100 * k / N);
  const knee = a.poses.map(p => p.knee_angle === null ? NaN : p.knee_angle * DEG);
  const series = [{ x: pct, y: knee, label: 'linkage knee angle (deg)', color: '#1f6fb2' }];
  if (target) {
    series.push({ x: target.pct, y: target.mean, label: 'gait target, mean (deg)', color: '#1b7f3b', dash: '5 3' });
    series.push({ x: target.pct, y: target.mean.map((m, i) => m + target.sd[i]), color: '#9cc9a8', dash: '2 3' });
    series.push({ x: target.pct, y: target.mean.map((m, i) => m - target.sd[i]), label: 'mean ± 1 SD', color: '#9cc9a8', dash: '2 3' });
  }
  linePlot($('plot-knee'), { series, xlabel: 'gait cycle (%)', ylabel: 'knee angle (deg)', xmin: 0, xmax: 100 });
  const mu = a.poses.map(p => p.mu === null ? NaN : p.mu * DEG);
  const lim = a.mu_limit_rad * DEG;
  linePlot($('plot-mu'), {
    series: [{ x: pct, y: mu, label: 'μ (deg)' }],
    hlines: [{ y: lim, label: `${fmt(lim, 'deg', 3)} limit` }, { y: 180 - lim, label: `${fmt(180 - lim, 'deg', 3)}` }],
    xlabel: 'gait cycle (%)', ylabel: 'transmission angle (deg)', xmin: 0, xmax: 100, ymin: 0, ymax: 180,
  });
  linePlot($('plot-tr'), {
    series: [{ x: pct, y: a.poses.map(p => p.torque_ratio ?? NaN), label: 'virtual work (with η)' },
      { x: pct, y: a.poses.map(p => p.torque_ratio_eq19 ?? NaN), label: 'paper Eq 19', color: '#a05a00', dash: '4 3' }],
    xlabel: 'gait cycle (%)', ylabel: 'torque ratio (N·m/N·m)', xmin: 0, xmax: 100,
  });
}

/** Draws pose `pose` of the current analysis; the joint circles carry their position in mm. */
function drawPose() {
  const svg = $('linkage');
  if (!analysis) return;
  const a = analysis;
  const p = a.poses[pose];
  $('cycle').value = pose;
  $('cycle-pct').textContent = `${fmt(100 * pose / N, '%', 3)}`;
  $('pose-pct').textContent = fmt(100 * pose / N, '%', 3);
  const all = a.poses.map(q => joints(a, q)).flatMap(j => [j.O, j.A, j.B, j.C]).filter(Boolean);
  const xs = all.map(q => q[0]), ys = all.map(q => -q[1]);
  const pad = 12;
  const x0 = Math.min(...xs) - pad, x1 = Math.max(...xs) + pad, y0 = Math.min(...ys) - pad, y1 = Math.max(...ys) + pad;
  svg.setAttribute('viewBox', `${x0} ${y0} ${x1 - x0} ${y1 - y0}`);
  svg.replaceChildren();
  const s = Math.max(x1 - x0, y1 - y0) / 400; // one screen pixel at 400 px wide, in mm
  const j = joints(a, p);
  const line = (P, Q, color, w, id) => svgEl('line', { id, x1: P[0], y1: -P[1], x2: Q[0], y2: -Q[1], stroke: color, 'stroke-width': w * s, 'stroke-linecap': 'round' }, svg);
  // trace of B over the cycle
  const trace = a.poses.map(q => joints(a, q).B).filter(Boolean);
  if (trace.length > 1) svgEl('path', { d: 'M' + trace.map(q => `${q[0]},${-q[1]}`).join('L'), fill: 'none', stroke: '#c9d3e0', 'stroke-width': 1.2 * s, 'stroke-dasharray': `${4 * s} ${3 * s}` }, svg);
  line(j.O, j.C, '#5b6575', 5, 'link-ground');
  line(j.O, j.A, '#17324d', 4, 'link-crank');
  if (j.B) {
    const knee = a.knee_link === 'rocker' ? 'rocker' : 'coupler';
    line(j.A, j.B, knee === 'coupler' ? '#1f6fb2' : '#17324d', knee === 'coupler' ? 6 : 4, 'link-coupler');
    line(j.C, j.B, knee === 'rocker' ? '#1f6fb2' : '#17324d', knee === 'rocker' ? 6 : 4, 'link-rocker');
  }
  for (const [name, P] of Object.entries(j)) {
    if (!P) continue;
    svgEl('circle', { id: `joint-${name}`, cx: P[0], cy: -P[1], r: 3.2 * s, fill: '#fff', stroke: '#17324d', 'stroke-width': 1.5 * s, 'data-x-mm': P[0], 'data-y-mm': P[1] }, svg);
    const t = svgEl('text', { x: P[0] + 5 * s, y: -P[1] - 5 * s, style: `font-size:${9 * s}px` }, svg);
    t.textContent = name;
  }
  if (!p.assembled) {
    const t = svgEl('text', { x: x0 + 6 * s, y: y0 + 16 * s, style: `font-size:${10 * s}px`, fill: '#b3261e', id: 'not-assembled' }, svg);
    t.textContent = `does not assemble at θ1 = ${fmt(p.theta1 * DEG, 'deg', 4)}`;
  }
  $('knee-angle').textContent = p.knee_angle === null ? 'not assembled' : fmt(p.knee_angle * DEG, 'deg', 4);
  $('pose-mu').textContent = p.mu === null ? '—' : fmt(p.mu * DEG, 'deg', 4);
  $('pose-tr').textContent = p.torque_ratio === null ? '—' : fmt(p.torque_ratio, '', 4);
}

async function loadTarget() {
  const r = await fetch('/assets/gait/schwartz2008_sagittal_mean_sd.csv');
  const lines = (await r.text()).trim().split('\n');
  const head = lines[0].split(',');
  const ip = head.indexOf('gait_cycle_pct'), im = head.indexOf('Free_knee_mean_deg'), is = head.indexOf('Free_knee_sd_deg');
  const rows = lines.slice(1).map(l => l.split(',').map(Number));
  target = { pct: rows.map(r => r[ip]), mean: rows.map(r => r[im]), sd: rows.map(r => r[is]) };
}

function tick(t) {
  if (playing && analysis) {
    const next = Math.floor(t / 40) % N; // 2 s per cycle
    if (next !== pose) { pose = next; drawPose(); }
  }
  requestAnimationFrame(tick);
}

async function init() {
  // Defaults: the library's own (Table 5), read from an empty request.
  const d = await api('/api/v1/fourbar/analyze', {});
  const L = d.json.linkage;
  const r = v => Number(v.toFixed(4));
  state = urlState.read({
    r1: r(L.r1_mm), r2: r(L.r2_mm), r3: r(L.r3_mm), rb: r(L.rb_mm), theta0: r(L.theta0_rad * DEG),
    branch: d.json.branch, knee_link: d.json.knee_link, knee_flexion: 'cw', phase: 0, play: '1',
  });
  for (const k of ['r1', 'r2', 'r3', 'rb', 'theta0']) controls[k].set(state[k]);
  $('branch').value = state.branch; $('knee_link').value = state.knee_link; $('knee_flexion').value = state.knee_flexion;
  $('phase').value = state.phase; $('phase-range').value = state.phase;
  playing = state.play !== '0';
  $('play').textContent = playing ? 'pause' : 'play';
  await loadTarget();
  await request(performance.now());
  document.body.dataset.ready = '1';
  requestAnimationFrame(tick);
}

init().catch(e => showError($('error'), String(e)));
