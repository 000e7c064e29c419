// limbkit serve: what every page shares. The API call, number formatting with units, the URL
// state, SVG helpers and a small line plot. No physics here: every number comes from the API.

/** Calls a POST route with a JSON body; resolves to {ok, status, json, run} (run = the id of
 *  the stored files when `files` was asked for). Rejects only on network failure or abort. */
export async function api(path, body, { files = false, signal } = {}) {
  const url = files ? `${path}?files=1` : path;
  const r = await fetch(url, {
    method: 'POST',
    headers: { 'content-type': 'application/json' },
    body: JSON.stringify(body ?? {}),
    signal,
  });
  let json = null;
  try { json = await r.json(); } catch { json = { error: `HTTP ${r.status} without a JSON body` }; }
  return { ok: r.ok, status: r.status, json, run: r.headers.get('x-limbkit-run') };
}

/** The names of a stored run's files. */
export async function runFiles(id) {
  const r = await fetch(`/api/v1/runs/${encodeURIComponent(id)}`);
  if (!r.ok) return [];
  return (await r.json()).files;
}

/** The download URL of file `name` of run `id`. */
export function fileUrl(id, name) {
  return `/api/v1/runs/${encodeURIComponent(id)}/files/${name.split('/').map(encodeURIComponent).join('/')}`;
}

/** `value unit` with `digits` significant digits; "—" for null/undefined/non-finite. */
export function fmt(value, unit = '', digits = 4) {
  if (value === null || value === undefined || (typeof value === 'number' && !Number.isFinite(value))) return '—';
  if (typeof value !== 'number') return `${value}${unit ? ' ' + unit : ''}`;
  let s;
  const a = Math.abs(value);
  if (a !== 0 && (a >= 1e6 || a < 1e-3)) s = value.toExponential(digits - 1);
  else s = Number(value.toPrecision(digits)).toString();
  return unit ? `${s} ${unit}` : s;
}

export const DEG = 180 / Math.PI;

/** Creates an element with attributes and children (strings or nodes). */
export function el(tag, attrs = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs)) {
    if (k === 'class') e.className = v;
    else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else if (v !== undefined && v !== null && v !== false) e.setAttribute(k, v === true ? '' : v);
  }
  for (const c of children.flat()) if (c !== null && c !== undefined) e.append(c);
  return e;
}

const SVGNS = 'http://www.w3.org/2000/svg';
/** Creates an SVG element with attributes. */
export function svgEl(tag, attrs = {}, parent = null) {
  const e = document.createElementNS(SVGNS, tag);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (parent) parent.append(e);
  return e;
}

/** A table of [label, value] rows into `node` (values already carry their unit). */
export function kvTable(node, rows) {
  node.replaceChildren(el('table', { class: 'kv' },
    rows.map(([k, v, cls]) => el('tr', {}, el('td', {}, k), el('td', { class: 'num ' + (cls ?? '') }, v)))));
}

/** The page state in the URL query: read with defaults, write with replaceState. */
export const urlState = {
  read(defaults) {
    const q = new URLSearchParams(location.search);
    const out = { ...defaults };
    for (const k of Object.keys(defaults)) if (q.has(k)) out[k] = q.get(k);
    return out;
  },
  write(state) {
    const q = new URLSearchParams();
    for (const [k, v] of Object.entries(state)) q.set(k, v);
    history.replaceState(null, '', `${location.pathname}?${q}`);
  },
};

/** A line plot into `svg` (viewBox 0 0 W H): series [{x:[], y:[], color, label, dash}],
 *  horizontal lines [{y, color, label}], axis labels with their units. */
export function linePlot(svg, { series, hlines = [], xlabel = '', ylabel = '', xmin, xmax, ymin, ymax }) {
  const W = 420, H = 240, L = 52, R = 10, T = 12, B = 34;
  svg.setAttribute('viewBox', `0 0 ${W} ${H}`);
  svg.replaceChildren();
  const xs = series.flatMap(s => s.x.filter((_, i) => Number.isFinite(s.y[i])));
  const ys = series.flatMap(s => s.y.filter(Number.isFinite)).concat(hlines.map(h => h.y));
  let x0 = xmin ?? Math.min(...xs), x1 = xmax ?? Math.max(...xs);
  let y0 = ymin ?? Math.min(...ys), y1 = ymax ?? Math.max(...ys);
  if (!Number.isFinite(x0) || !Number.isFinite(x1)) { x0 = 0; x1 = 1; }
  if (!Number.isFinite(y0) || !Number.isFinite(y1)) { y0 = 0; y1 = 1; }
  if (x1 === x0) x1 = x0 + 1;
  if (y1 === y0) { y0 -= 1; y1 += 1; }
  const pad = (y1 - y0) * 0.06; y0 -= pad; y1 += pad;
  const px = x => L + (x - x0) / (x1 - x0) * (W - L - R);
  const py = y => H - B - (y - y0) / (y1 - y0) * (H - T - B);
  svgEl('rect', { x: L, y: T, width: W - L - R, height: H - T - B, fill: 'none', stroke: '#d8dde5' }, svg);
  for (const [v, anchor] of [[x0, 'start'], [x1, 'end']]) {
    svgEl('text', { x: px(v), y: H - B + 13, 'text-anchor': anchor }, svg).textContent = fmt(v, '', 3);
  }
  for (const v of [y0 + pad, y1 - pad]) {
    svgEl('text', { x: L - 4, y: py(v) + 4, 'text-anchor': 'end' }, svg).textContent = fmt(v, '', 3);
  }
  svgEl('text', { x: (L + W - R) / 2, y: H - 4, 'text-anchor': 'middle' }, svg).textContent = xlabel;
  svgEl('text', { x: 12, y: (T + H - B) / 2, transform: `rotate(-90 12 ${(T + H - B) / 2})`, 'text-anchor': 'middle' }, svg).textContent = ylabel;
  for (const h of hlines) {
    svgEl('line', { x1: L, x2: W - R, y1: py(h.y), y2: py(h.y), stroke: h.color ?? '#b3261e', 'stroke-dasharray': '4 3' }, svg);
    if (h.label) svgEl('text', { x: W - R - 4, y: py(h.y) - 3, 'text-anchor': 'end', fill: h.color ?? '#b3261e' }, svg).textContent = h.label;
  }
  let ly = T + 12;
  for (const s of series) {
    let d = '', pen = false;
    s.x.forEach((x, i) => {
      const y = s.y[i];
      if (!Number.isFinite(y) || !Number.isFinite(x)) { pen = false; return; }
      d += `${pen ? 'L' : 'M'}${px(x).toFixed(2)},${py(y).toFixed(2)}`; pen = true;
    });
    svgEl('path', { d, fill: 'none', stroke: s.color ?? '#1f6fb2', 'stroke-width': 1.6, 'stroke-dasharray': s.dash ?? '' }, svg);
    if (s.label) {
      svgEl('line', { x1: L + 8, x2: L + 26, y1: ly - 4, y2: ly - 4, stroke: s.color ?? '#1f6fb2', 'stroke-width': 2, 'stroke-dasharray': s.dash ?? '' }, svg);
      svgEl('text', { x: L + 30, y: ly }, svg).textContent = s.label;
      ly += 14;
    }
  }
  return { px, py };
}

/** Shows `message` (or clears it) in the page's error box. */
export function showError(node, message) {
  node.textContent = message ?? '';
  node.hidden = !message;
}

/** Reads a File as base64 (for the "$files" key of a request body). */
export function fileToBase64(file) {
  return new Promise((resolve, reject) => {
    const r = new FileReader();
    r.onerror = () => reject(r.error);
    r.onload = () => resolve(String(r.result).split(',', 2)[1] ?? '');
    r.readAsDataURL(file);
  });
}

/** The shared page header with `here` highlighted. */
export function header(here) {
  const links = [['/fourbar', 'Four-bar knee'], ['/cycloid', 'Cycloid disc'], ['/knee', 'Knee study'], ['/leg', 'Leg energy']];
  const h = el('header', {}, el('a', { class: 'brand', href: '/' }, 'limbkit'),
    links.map(([href, text]) => el('a', { href, class: href === here ? 'here' : '' }, text)));
  document.body.prepend(h);
}

/** The motor catalog's names (crates/limbkit/data/motors; a Rust test checks this list against
 *  the library's catalog). */
export const MOTORS = [
  'maxon_ec4pole30_305014', 'maxon_ec4pole30_305013', 'maxon_ec45flat_70w_24v', 'maxon_ec45flat_50w_24v',
  'dephy_actpack41_direct_drive', 'al_kouzbary_2022_outrunner', 'ege_kucuk_2023', 'ege_kucuk_2023_printed',
];
