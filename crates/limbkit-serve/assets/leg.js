// Leg energy page: infill, gear ratio and motor → POST /api/v1/leg/simulate (the document of
// `limbkit leg simulate --format json`): energy per actuator over one gait cycle and battery
// life; "optimize" → POST /api/v1/leg/optimize (`limbkit leg optimize`, the drive space).
import { api, fmt, el, kvTable, urlState, showError, header, MOTORS } from '/assets/common.js';

header('/leg');
const $ = id => document.getElementById(id);
for (const m of MOTORS) $('motor').append(el('option', { value: m }, m));
let defaults = null;
let state = urlState.read({ infill1: 60, infill2: 60, ratio: 15, motor: 'ege_kucuk_2023', mode: 'load-disturbance' });

function bind(key) {
  const range = $(`${key}-range`), box = $(key);
  if (range) {
    range.value = state[key]; box.value = state[key];
    range.addEventListener('input', () => { box.value = range.value; state[key] = range.value; });
    range.addEventListener('change', () => simulate());
    box.addEventListener('change', () => { range.value = box.value; state[key] = box.value; simulate(); });
  } else {
    box.value = state[key];
    box.addEventListener('change', () => { state[key] = box.value; simulate(); });
  }
}
for (const k of ['infill1', 'infill2', 'ratio', 'motor', 'mode']) bind(k);
$('run').addEventListener('click', () => simulate());
$('optimize').addEventListener('click', () => optimize());

/** The built-in seed 001 study (GET …/default) with this page's changes: a body is a whole
 *  study file. Another motor than the study's preset drops the preset's overrides. */
function body() {
  const b = structuredClone(defaults);
  b.design.infill = [Number(state.infill1), Number(state.infill2)];
  b.gearbox.ratio = Number(state.ratio);
  if (state.motor !== defaults.motor.preset) b.motor = { preset: state.motor };
  b.simulation.mode = state.mode;
  return b;
}

async function simulate() {
  urlState.write(state);
  $('status').className = 'banner'; $('status').textContent = 'simulating one gait cycle…';
  const r = await api('/api/v1/leg/simulate', body());
  if (!r.ok) {
    showError($('error'), r.json.error);
    $('status').className = 'banner bad'; $('status').textContent = 'not simulated: see the message';
    document.body.dataset.ready = '1';
    return;
  }
  showError($('error'), '');
  const d = r.json;
  $('status').className = `banner ${d.status === 'ok' ? 'ok' : 'warn'}`;
  $('status').textContent = `simulation ${d.status}; ${fmt(d.total_energy_j, 'J')} per gait cycle, ${fmt(d.total_avg_power_w, 'W')} on average${d.energy_balance_closes ? '; the energy balance closes' : ''}`;
  const head = ['joint', 'energy', 'resistive', 'inductive', 'back EMF', 'avg power', 'peak power', 'max current', 'max torque'];
  $('energy').replaceChildren(el('table', { class: 'kv', id: 'energy-table' },
    el('tr', {}, head.map(h => el('th', {}, h))),
    d.actuators.map(a => el('tr', {}, el('td', {}, String(a.joint)),
      [[a.energy_j, 'J'], [a.energy_resistive_j, 'J'], [a.energy_inductive_j, 'J'], [a.energy_emf_j, 'J'], [a.avg_power_w, 'W'], [a.peak_power_w, 'W'], [a.max_current_a, 'A'], [a.max_torque_nm, 'N·m']]
        .map(([v, u]) => el('td', { class: 'num' }, fmt(v, u))))),
    el('tr', {}, el('td', {}, 'total'), el('td', { class: 'num' }, fmt(d.total_energy_j, 'J')))));
  const bd = d.battery_design, w = bd?.with_regeneration, wo = bd?.without_regeneration;
  kvTable($('battery'), [
    ['infill (link 1, link 2)', d.design.infill_pct.map(x => fmt(x, '%', 3)).join(', ')],
    ['link masses', d.design.masses_kg.map(x => fmt(x, 'kg')).join(', ')],
    ['battery life (paper formula)', d.battery ? `${fmt(d.battery.hours, 'h')}, ${fmt(d.battery.steps, 'steps', 5)}` : '—'],
    ['with regeneration', w ? `${fmt(w.runtime_h, 'h')}, ${fmt(w.steps, 'steps', 5)} (${fmt(w.energy_per_cycle_j, 'J')} per cycle)` : '—'],
    ['without regeneration', wo ? `${fmt(wo.runtime_h, 'h')}, ${fmt(wo.steps, 'steps', 5)}` : '—'],
    ['battery efficiency', bd ? fmt(bd.efficiency * 100, '%', 3) : '—'],
  ]);
  document.body.dataset.ready = '1';
}

async function optimize() {
  $('opt').textContent = 'optimizing (exhaustive oracle and PSO repeats)…';
  $('optimize').disabled = true;
  const r = await api('/api/v1/leg/optimize', body());
  $('optimize').disabled = false;
  if (!r.ok) { $('opt').textContent = r.json.error; return; }
  const o = r.json.optimum;
  kvTable($('opt'), [
    ['optimum energy per cycle', fmt(o.energy_j, 'J')],
    ['infill', o.infill_pct.map(x => fmt(x, '%', 3)).join(', ')],
    ...o.joints.map(j => [`joint ${j.joint}`, `${j.motor}, ${fmt(j.ratio, ':1', 3)}, ${fmt(j.energy_j, 'J')}`]),
    ['PSO found the optimum', `${r.json.pso_found} of ${r.json.repeats.length} repeats`],
  ]);
}

async function init() {
  defaults = await (await fetch('/api/v1/leg/simulate/default')).json();
  await simulate();
}
init().catch(e => showError($('error'), String(e)));
