// raymcl-web's page: one WebSocket to the server, the state it keeps, the panels and tools.
// window.raymcl exposes the state and the map's coordinate transform (the tests read them).
import { decodeBinary, Kind, STATUS_NAMES } from './protocol.js';
import { MapView } from './map_view.js';
import { TimePlot } from './plot.js';
import { DepthView } from './depth_view.js';

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);
const MAX_TRAJECTORY = 20000;
const MAX_SAMPLES = 3000;

const state = {
  hello: null, connected: false, estimate: null, particles: null, status: null, depth: null,
  server: null, playback: null, sliceHeight: null, trajectory: [], samples: [], lastReply: null,
  errors: [],  // uncaught script errors (the tests require none)
  counts: { messages: 0, estimate: 0, particles: 0, status: 0, depth: 0, map: 0, free: 0, bytes: 0 },
};

window.addEventListener('error', (e) => state.errors.push(String(e.message)));
window.addEventListener('unhandledrejection', (e) => state.errors.push(String(e.reason)));

let socket = null;
let retryMs = 500;
const view = new MapView($('map'), (x, y, yaw) => send({ type: 'init_pose', x, y, yaw, token: token() }));
view.state = state;
view.topInset = () => $('toolbar').getBoundingClientRect().height;
const plot = new TimePlot($('plot'));
const depthView = new DepthView($('depth-measured'), $('depth-simulated'), $('depth-bar'));

function token() { return $('token').value || params.get('token') || ''; }

function send(message) {
  if (socket && socket.readyState === WebSocket.OPEN) socket.send(JSON.stringify(message));
}

function toast(text, bad = false) {
  const t = $('toast');
  t.textContent = text;
  t.classList.toggle('bad', bad);
  t.hidden = false;
  clearTimeout(toast.timer);
  toast.timer = setTimeout(() => { t.hidden = true; }, 4000);
}

function rows(table, entries) {
  table.replaceChildren(...entries.map(([k, v]) => {
    const tr = document.createElement('tr');
    const a = document.createElement('td');
    const b = document.createElement('td');
    a.textContent = k;
    b.textContent = v;
    b.className = 'num';
    tr.append(a, b);
    return tr;
  }));
}

const num = (x, digits = 2) => (x === null || x === undefined || !Number.isFinite(x) ? '—' : x.toFixed(digits));
const deg = (rad) => (rad === null || !Number.isFinite(rad) ? '—' : (rad * 180 / Math.PI).toFixed(1) + '°');

// --- messages -------------------------------------------------------------------------------
function onHello(h) {
  state.hello = h;
  $('map-name').textContent = `${h.map.name} (${h.map.triangles} triangles)`;
  $('mode').textContent = h.mode === 'log' ? `recorded run: ${h.log.name}` : 'live';
  $('playback').hidden = h.mode !== 'log';
  const canInit = h.mode === 'live' && !h.read_only;
  $('set-pose').disabled = !canInit;
  $('global-init').disabled = !canInit;
  $('set-pose').title = canInit ? $('set-pose').title : 'read-only server';
  $('token').hidden = !(canInit && h.token_required && !params.get('token'));
  $('status-channel').textContent = h.channels.status;
  $('depth-size').textContent = `${h.camera.decimated_width}×${h.camera.decimated_height}`;
  if (h.mode === 'log') {
    $('timeline').max = String(h.log.duration);
  }
  view.setBounds(h.map);
  if ($('slow-link').checked) sendRates();
  // A link to a moment of a recorded run: ?t=SECONDS opens it there, paused.
  if (h.mode === 'log' && params.has('t') && !onHello.seeked) {
    onHello.seeked = true;
    send({ type: 'pause' });
    send({ type: 'seek', t: Math.max(0, Number(params.get('t')) || 0) });
  }
}

function onEstimate(e) {
  state.estimate = e;
  state.counts.estimate += 1;
  if (e.x !== null && e.y !== null) {
    const t = state.trajectory;
    const last = t[t.length - 1];
    if (!last || Math.hypot(e.x - last[0], e.y - last[1]) >= 0.01) t.push([e.x, e.y]);
    if (t.length > MAX_TRAJECTORY) state.trajectory = t.filter((_, i) => i % 2 === 0);
  }
  state.samples.push([e.t, e.ll, e.n, e.lat, e.ms, e.st]);
  if (state.samples.length > MAX_SAMPLES) state.samples.splice(0, state.samples.length - MAX_SAMPLES);
  const badge = $('filter-status');
  badge.textContent = STATUS_NAMES[e.st] || String(e.st);
  badge.className = `badge s${e.st}`;
  const sx = e.cxx > 0 ? Math.sqrt(e.cxx) : null, sy = e.cyy > 0 ? Math.sqrt(e.cyy) : null;
  rows($('estimate-table'), [
    ['position x, y, z (m)', `${num(e.x)}, ${num(e.y)}, ${num(e.z)}`],
    ['heading', deg(e.yaw)],
    ['σx, σy (m)', `${num(sx, 3)}, ${num(sy, 3)}`],
    ['σ heading', e.vyaw > 0 ? deg(Math.sqrt(e.vyaw)) : '—'],
    ['particles', String(e.n)],
    ['ESS', num(e.ess, 0)],
    ['clusters, heaviest share', `${e.cl}, ${num(e.mass)}`],
    ['log-likelihood / pixel', num(e.ll, 3)],
    ['valid pixels', String(e.vp)],
    ['step, latency (ms)', `${num(e.ms, 1)}, ${num(e.lat, 1)}`],
    ['frame, time (s)', `${e.f}, ${num(e.t, 3)}`],
  ]);
  plot.requestDraw(state.samples);
  view.requestDraw();
}

function onStatus(s) {
  state.status = s;
  state.counts.status += 1;
  rows($('status-table'), [
    ['frames received', String(s.received)],
    ['processed', String(s.processed)],
    ['dropped', String(s.dropped)],
    ['rejected', String(s.rejected)],
    ['VO received / rejected', `${s.odometry_received} / ${s.odometry_rejected}`],
    ['init received / rejected', `${s.init_received} / ${s.init_rejected}`],
    ['undecodable messages', String(s.undecodable)],
    ['particles', String(s.particles)],
    ['filter', STATUS_NAMES[s.filter_status] || String(s.filter_status)],
    ['uptime (s)', num(s.uptime, 0)],
  ]);
  $('reasons').replaceChildren(...s.reasons.map(([reason, count]) => {
    const li = document.createElement('li');
    li.textContent = `${reason}: ${count}`;
    return li;
  }));
  $('last-error').textContent = s.last_error ? `last: ${s.last_error}` : '';
}

function onServer(s) {
  state.server = s;
  rows($('server-table'), [
    ['viewers', String(s.clients)],
    ['to this page', `${(s.bytes / 1024).toFixed(0)} KiB, ${(s.bytes_per_s / 1024).toFixed(1)} KiB/s`],
    ['not sent (rate caps)', String(s.dropped)],
    ['refused requests', String(s.rejected)],
    ['bus messages / bad', `${s.bus_messages} / ${s.bus_rejected}`],
  ]);
}

function onPlayback(p) {
  state.playback = p;
  $('play').textContent = p.playing ? 'Pause' : 'Play';
  if (!onPlayback.dragging) $('timeline').value = String(p.t);
  $('timeline').max = String(p.duration);
  $('time-label').textContent = `${p.t.toFixed(1)} / ${p.duration.toFixed(1)} s`;
}

function reset() {
  state.trajectory = [];
  state.samples = [];
  state.particles = null;
  state.estimate = null;
  view.requestDraw();
  plot.requestDraw(state.samples);
}

function onHistory(h) {
  for (const [, x, y] of h.trajectory) if (x !== null && y !== null) state.trajectory.push([x, y]);
  for (const s of h.samples) state.samples.push(s);
  view.requestDraw();
  plot.requestDraw(state.samples);
}

function onReply(r) {
  state.lastReply = r;
  toast(r.message, !r.ok);
}

function onText(text) {
  let m;
  try { m = JSON.parse(text); } catch (e) { return; }
  switch (m.type) {
    case 'hello': return onHello(m);
    case 'estimate': return onEstimate(m);
    case 'status': return onStatus(m);
    case 'server': return onServer(m);
    case 'playback': return onPlayback(m);
    case 'history': return onHistory(m);
    case 'reset': return reset();
    case 'init_pose': case 'init_global': case 'error': return onReply(m);
    default: return undefined;
  }
}

function onBinary(buffer) {
  const m = decodeBinary(buffer);
  if (!m) return;
  if (m.kind === Kind.MAP) {
    state.counts.map += 1;
    state.sliceHeight = m.height;
    $('slice-height').textContent = m.height.toFixed(2);
    view.setSegments(m.segments);
  } else if (m.kind === Kind.FREE_SPACE) {
    state.counts.free += 1;
    view.setFreeSpace(m);
  } else if (m.kind === Kind.PARTICLES) {
    state.counts.particles += 1;
    state.particles = m;
    $('cloud-count').textContent = m.n === m.total ? `${m.n}` : `${m.n} of ${m.total}`;
    view.requestDraw();
  } else if (m.kind === Kind.DEPTH) {
    state.counts.depth += 1;
    state.depth = m;
    $('depth-none').hidden = true;
    $('depth-images').hidden = false;
    depthView.show(m);
  }
}

function connect() {
  socket = new WebSocket(`ws://${location.host}/ws`);
  socket.binaryType = 'arraybuffer';
  socket.onopen = () => {
    state.connected = true;
    retryMs = 500;
    $('connection').textContent = 'connected';
    $('connection').className = 'badge ok';
    // A reconnect starts over: the server sends the history again.
    reset();
  };
  socket.onmessage = (ev) => {
    state.counts.messages += 1;
    if (typeof ev.data === 'string') {
      state.counts.bytes += ev.data.length;
      onText(ev.data);
    } else {
      state.counts.bytes += ev.data.byteLength;
      onBinary(ev.data);
    }
  };
  socket.onclose = () => {
    state.connected = false;
    $('connection').textContent = 'disconnected';
    $('connection').className = 'badge off';
    setTimeout(connect, retryMs);
    retryMs = Math.min(5000, retryMs * 2);
  };
}

// --- tools ----------------------------------------------------------------------------------
function sendRates() {
  const slow = $('slow-link').checked;
  const r = state.hello ? state.hello.rates : { estimate: 30, particles: 2, depth: 2 };
  send(slow ? { type: 'rates', estimate: 5, particles: 0.5, depth: 0.5 }
            : { type: 'rates', estimate: r.estimate, particles: r.particles, depth: r.depth });
}

$('set-pose').addEventListener('click', () => {
  view.setPoseMode(!view.poseMode);
  $('set-pose').classList.toggle('active', view.poseMode);
});
const observer = new MutationObserver(() => $('set-pose').classList.toggle('active', view.poseMode));
observer.observe($('map'), { attributes: true, attributeFilter: ['class'] });

$('global-init').addEventListener('click', () => {
  // Two clicks within three seconds: a global initialisation throws the current estimate away.
  const b = $('global-init');
  if (!b.classList.contains('confirm')) {
    b.classList.add('confirm');
    b.textContent = 'Confirm global init';
    b.timer = setTimeout(() => { b.classList.remove('confirm'); b.textContent = 'Global init'; }, 3000);
    return;
  }
  clearTimeout(b.timer);
  b.classList.remove('confirm');
  b.textContent = 'Global init';
  send({ type: 'init_global', token: token() });
});
$('fit').addEventListener('click', () => view.fit());
// ?follow=1 keeps the estimate in view, ?zoom=PX_PER_M sets the scale: links to a close-up.
if (params.get('follow') === '1') { $('follow').checked = true; view.follow = true; }
if (params.has('zoom')) view.zoomTo = Math.min(2000, Math.max(0.5, Number(params.get('zoom')) || 20));
$('follow').addEventListener('change', (e) => { view.follow = e.target.checked; view.requestDraw(); });
$('slow-link').addEventListener('change', sendRates);
$('play').addEventListener('click', () => {
  send({ type: state.playback && state.playback.playing ? 'pause' : 'play' });
});
$('timeline').addEventListener('input', (e) => {
  onPlayback.dragging = true;
  const now = performance.now();
  if (!onPlayback.lastSeek || now - onPlayback.lastSeek > 100) {
    onPlayback.lastSeek = now;
    send({ type: 'seek', t: Number(e.target.value) });
  }
});
$('timeline').addEventListener('change', (e) => {
  onPlayback.dragging = false;
  send({ type: 'seek', t: Number(e.target.value) });
});
$('speed').addEventListener('change', (e) => send({ type: 'speed', speed: Number(e.target.value) }));
window.addEventListener('keydown', (e) => {
  if (e.target instanceof HTMLInputElement && e.target.type !== 'checkbox') return;
  if (e.key === 'Escape') view.setPoseMode(false);
  else if (e.key === 'f' || e.key === 'F') view.fit();
  else if (e.key === 'c' || e.key === 'C') { $('follow').click(); }
  else if (e.key === ' ' && state.hello && state.hello.mode === 'log') { e.preventDefault(); $('play').click(); }
});

window.raymcl = {
  state,
  view,
  /** True once the hello and the map have arrived. */
  ready: () => state.hello !== null && state.counts.map > 0,
  send,
};
connect();
