// swarmctl view's page: draws the state the server pushes (Server-Sent
// Events on /events: a snapshot, then frames). Plain JS and SVG, nothing
// loaded from anywhere else. The state itself is decided by the server
// (lib/view/view_model.h); this only draws it.
'use strict';

(function () {
  const SVG = 'http://www.w3.org/2000/svg';
  const params = new URLSearchParams(location.search);
  const projector = params.get('projector') === '1';
  const TRAIL_AGES_MS = [10000, 30000, 60000, 120000];
  const TRAIL_OPACITY = [0.75, 0.45, 0.25, 0.1];
  const STATE_COLOURS = {
    'wander': '#4575b4', 'go to task': '#fdae61', 'carry': '#f46d43', 'releasing': '#fee090',
    'go to centre': '#74add1', 'stopped': '#7f7f7f', 'none': '#d9d9d9',
  };

  const view = {
    mode: null, connected: false, frames: 0, snapshots: 0, t: 0,
    arena: null, robots: [], counters: {}, exchanges: [], built: [], replay: null,
    exchangesSeen: 0, rejectedSeen: 0, lifetime: 3000, errors: [],
    summary() {
      return {
        robots: this.robots.map(r => ({ id: r.id, i: r.i, n: r.n, performed: r.performed, accepted: r.accepted,
          rejected: r.rejected, sent: r.sent, suspensions: r.suspensions })),
        F_t_ms: this.counters.F_t_ms, AC_bytes: this.counters.AC_bytes,
        proofs_accepted: this.counters.proofs_accepted, robots_complete: this.counters.robots_complete,
      };
    },
  };
  window.swarmView = view;

  const trails = new Map();      // robot id -> [[t, x, y], ...]
  const seenExchanges = new Set();

  function el(name, attrs, parent) {
    const e = document.createElementNS(SVG, name);
    for (const k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  }
  function clear(node) { while (node.firstChild) node.removeChild(node.firstChild); }
  const $ = id => document.getElementById(id);

  // ---- the arena, drawn once per snapshot
  function drawArena(a) {
    const side = a.side_m, cell = side / a.cells;
    const svg = $('arena');
    svg.setAttribute('viewBox', `0 0 ${side} ${side}`);
    $('flip').setAttribute('transform', `matrix(1 0 0 -1 0 ${side})`);
    const cells = $('cells'), tasks = $('tasks'), walls = $('walls');
    clear(cells); clear(tasks); clear(walls);
    for (let x = 0; x < a.cells; ++x) {
      for (let y = 0; y < a.cells; ++y) {
        const target = x === a.target[0] && y === a.target[1];
        el('rect', { x: x * cell, y: y * cell, width: cell, height: cell, class: target ? 'cell target' : 'cell' }, cells);
      }
    }
    for (const t of a.tasks) {
      el('rect', { x: t.x * cell + cell * 0.1, y: t.y * cell + cell * 0.1, width: cell * 0.8, height: cell * 0.8, class: 'task' }, tasks);
      if (t.label) text(tasks, t.label, t.x * cell + cell * 0.14, t.y * cell + cell * 0.8);
    }
    for (const w of a.walls) {
      el('rect', { x: w.x * cell + 0.01, y: w.y * cell + 0.01, width: cell - 0.02, height: cell - 0.02, class: 'planned' }, walls);
      // The wall's place in the build order, and what its builder reads there.
      const label = (a.labels[w.operation] || '').split(' -> ')[0];
      text(walls, `${w.operation + 1}${label ? ' ' + label : ''}`, w.x * cell + cell * 0.08, w.y * cell + cell * 0.85);
    }
    $('secrets').textContent = a.labels.length
      ? 'Labels from the plaintext mission (--mission).'
      : 'No plaintext mission: tasks and operations are not labelled (swarmctl view --mission labels them).';
  }

  // Text in the flipped group, upright.
  function text(parent, s, x, y, cls) {
    const t = el('text', { transform: `translate(${x} ${y}) scale(1 -1)`, class: cls || 'label' }, parent);
    t.textContent = s;
    return t;
  }

  // ---- each update
  function takeTrail(points, reset) {
    if (reset) trails.clear();
    for (const [id, t, x, y] of points) {
      if (!trails.has(id)) trails.set(id, []);
      trails.get(id).push([t, x / 1000, y / 1000]);
    }
  }

  function drawTrails(now) {
    const g = $('trails');
    clear(g);
    const oldest = TRAIL_AGES_MS[TRAIL_AGES_MS.length - 1];
    for (const [id, pts] of trails) {
      while (pts.length > 2 && now - pts[0][0] > oldest) pts.shift();
      const colour = '#6a51a3';
      // One polyline per age band, older ones fainter; bands share their end points.
      let band = [];
      let k = bandOf(now - (pts.length ? pts[0][0] : now));
      for (let i = 0; i < pts.length; ++i) {
        const b = bandOf(now - pts[i][0]);
        band.push(pts[i]);
        if (b !== k || i === pts.length - 1) {
          if (band.length > 1 && k >= 0) {
            el('polyline', { points: band.map(p => `${p[1]},${p[2]}`).join(' '), class: 'trail',
              stroke: colour, 'stroke-opacity': TRAIL_OPACITY[k] }, g);
          }
          band = [pts[i]];
          k = b;
        }
      }
    }
  }
  function bandOf(age) {
    for (let k = 0; k < TRAIL_AGES_MS.length; ++k) if (age <= TRAIL_AGES_MS[k]) return k;
    return -1;
  }

  function drawRobots() {
    const g = $('robots');
    clear(g);
    for (const r of view.robots) {
      const grp = el('g', { class: 'robot', 'data-id': r.id }, g);
      const colour = STATE_COLOURS[r.state] || '#ccc';
      if (projector) el('circle', { cx: r.x, cy: r.y, r: 0.075, fill: 'none', stroke: colour, 'stroke-width': 0.012 }, grp);
      el('circle', { cx: r.x, cy: r.y, r: 0.035, fill: colour }, grp);
      el('line', { x1: r.x, y1: r.y, x2: r.x + 0.055 * Math.cos(r.theta), y2: r.y + 0.055 * Math.sin(r.theta) }, grp);
      text(grp, `${r.id}  ${r.i}/${r.n}`, r.x + 0.042, r.y + 0.03, 'robot-label');
    }
  }

  function drawExchanges(now) {
    const g = $('lines');
    clear(g);
    const at = new Map(view.robots.map(r => [r.id, r]));
    for (const e of view.exchanges) {
      const a = at.get(e.from), b = at.get(e.to);
      if (!a || !b) continue;
      const fade = Math.max(0.15, 1 - (now - e.at) / view.lifetime);
      el('line', { x1: a.x, y1: a.y, x2: b.x, y2: b.y, class: 'exchange ' + (e.accepted ? 'ok' : 'bad'),
        'stroke-opacity': fade.toFixed(2), 'data-index': e.index }, g);
    }
  }

  function drawBuilt(a) {
    const g = $('built');
    clear(g);
    const cell = a.side_m / a.cells;
    for (const [x, y] of view.built) el('rect', { x: x * cell, y: y * cell, width: cell, height: cell, class: 'built' }, g);
  }

  function fmt(v, digits) {
    if (v === null || v === undefined) return '\u2013';
    return typeof v === 'number' ? v.toLocaleString('en', { maximumFractionDigits: digits || 0 }) : String(v);
  }

  function drawPanel() {
    const c = view.counters;
    const rows = [
      ['swarm time', fmt(c.t / 1000, 1) + ' s'],
      ['F_t', c.F_t_ms == null ? 'not yet (' + fmt(c.t / 1000, 1) + ' s so far)' : fmt(c.F_t_ms / 1000, 1) + ' s'],
      ['AC', fmt(c.AC_bytes) + ' B'],
      ['I_e', fmt(c.I_e, 3)],
      ['messages / s', fmt(c.messages_per_s, 1)],
      ['proofs accepted / rejected', fmt(c.proofs_accepted) + ' / ' + fmt(c.proofs_rejected)],
      ['robots holding all', fmt(c.robots_complete) + ' of ' + view.robots.length],
    ];
    const cb = $('counters').tBodies[0];
    clear(cb);
    for (const [k, v] of rows) {
      const tr = cb.insertRow();
      tr.insertCell().textContent = k;
      tr.insertCell().textContent = v;
    }
    const tb = $('robot-table').tBodies[0];
    clear(tb);
    for (const r of view.robots) {
      const tr = tb.insertRow();
      tr.dataset.id = r.id;
      if (r.n > 0 && r.i === r.n) tr.className = 'done';
      const cells = [r.id, r.state, `${r.i} / ${r.n}`, r.performed, r.learned, r.sent, r.accepted, r.rejected, r.suspensions];
      cells.forEach((v, k) => {
        const td = tr.insertCell();
        td.textContent = v;
        if (k === 1) td.className = 'state';
      });
    }
  }

  function drawReplay() {
    const r = view.replay;
    if (!r) return;
    $('replay').hidden = false;
    $('play').textContent = r.playing ? 'pause' : 'play';
    const speed = $('speed');
    if (document.activeElement !== speed && speed.value !== String(r.speed)) {
      const option = Array.from(speed.options).find(o => Number(o.value) === r.speed);
      if (option) speed.value = option.value;
    }
    if (!sliding) $('slider').value = r.end_ms > 0 ? Math.round(1000 * r.position_ms / r.end_ms) : 0;
    $('position').textContent = `${(r.position_ms / 1000).toFixed(1)} / ${(r.end_ms / 1000).toFixed(1)} s`;
  }

  function take(msg) {
    const snapshot = msg.kind === 'snapshot';
    if (snapshot) {
      view.arena = msg.arena;
      view.lifetime = msg.lifetime_ms || view.lifetime;
      drawArena(msg.arena);
      ++view.snapshots;
    } else {
      ++view.frames;
    }
    if (!view.arena) return;  // a frame before any snapshot: wait for one
    view.t = msg.t;
    view.robots = msg.robots.map(r => Object.assign(r, { x: r.x_mm / 1000, y: r.y_mm / 1000, theta: r.theta_mrad / 1000 }));
    view.counters = msg.counters;
    view.exchanges = msg.exchanges;
    view.built = msg.built;
    view.replay = msg.replay || null;
    for (const e of msg.exchanges) {
      const key = `${e.from}-${e.to}-${e.index}-${e.at}-${e.accepted}`;
      if (!seenExchanges.has(key)) {
        seenExchanges.add(key);
        ++view.exchangesSeen;
        if (!e.accepted) ++view.rejectedSeen;
      }
    }
    takeTrail(msg.trail, snapshot);
    drawBuilt(view.arena);
    drawTrails(msg.t);
    drawExchanges(msg.t);
    drawRobots();
    drawPanel();
    drawReplay();
  }

  // ---- the stream
  function connect() {
    const source = new EventSource('/events');
    source.onopen = () => {
      view.connected = true;
      $('link').textContent = 'connected';
      $('link').className = 'up';
    };
    source.onmessage = ev => take(JSON.parse(ev.data));
    source.onerror = () => {
      view.connected = false;
      $('link').textContent = 'not connected (retrying)';
      $('link').className = 'down';
    };
  }

  // ---- replay controls
  let sliding = false;
  function control(action, value) {
    return fetch('/control', { method: 'POST', headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ action, value }) });
  }
  $('play').addEventListener('click', () => control(view.replay && view.replay.playing ? 'pause' : 'play'));
  $('speed').addEventListener('change', e => control('speed', Number(e.target.value)));
  $('slider').addEventListener('input', () => { sliding = true; });
  $('slider').addEventListener('change', e => {
    sliding = false;
    if (view.replay) control('seek', Math.round(view.replay.end_ms * Number(e.target.value) / 1000));
  });
  view.control = control;

  // ---- projector mode: the arena through the calibration's homography
  let corners = null;
  function applyCalibration(reply) {
    corners = reply.corners;
    const H = reply.matrix;
    if (!H || H.length !== 3) return;
    const W = window.innerWidth, Hh = window.innerHeight, S = 1000;
    // page px = diag(W, H) . H . (box px -> arena unit square, y up)
    const F = [[1 / S, 0, 0], [0, -1 / S, 1], [0, 0, 1]];
    const D = [[W, 0, 0], [0, Hh, 0], [0, 0, 1]];
    const M = mul(D, mul(H, F));
    const [a, b, c] = M[0], [d, e, f] = M[1], [g, h, i] = M[2];
    $('arena-box').style.transform = `matrix3d(${a},${d},0,${g},${b},${e},0,${h},0,0,1,0,${c},${f},0,${i})`;
    placeHandles();
  }
  function mul(A, B) {
    return A.map((row, r) => B[0].map((_, c) => row.reduce((s, v, k) => s + v * B[k][c], 0)));
  }
  function placeHandles() {
    const box = $('handles');
    clear(box);
    if (!corners) return;
    corners.forEach((p, k) => {
      const h = document.createElement('div');
      h.className = 'handle';
      h.textContent = String(k + 1);
      h.style.left = (p[0] * window.innerWidth) + 'px';
      h.style.top = (p[1] * window.innerHeight) + 'px';
      h.addEventListener('pointerdown', ev => drag(ev, k, h));
      box.appendChild(h);
    });
  }
  function drag(ev, k, h) {
    ev.preventDefault();
    const move = e => {
      corners[k] = [e.clientX / window.innerWidth, e.clientY / window.innerHeight];
      h.style.left = e.clientX + 'px';
      h.style.top = e.clientY + 'px';
    };
    const up = () => {
      window.removeEventListener('pointermove', move);
      window.removeEventListener('pointerup', up);
      saveCalibration();
    };
    window.addEventListener('pointermove', move);
    window.addEventListener('pointerup', up);
  }
  function saveCalibration() {
    fetch('/calibration', { method: 'POST', headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ corners }) })
      .then(r => r.json())
      .then(reply => { if (reply.matrix) applyCalibration(reply); });
  }
  function loadCalibration() {
    fetch('/calibration').then(r => r.json()).then(applyCalibration);
  }
  if (projector) {
    document.body.classList.add('projector');
    loadCalibration();
    window.addEventListener('resize', loadCalibration);
    window.addEventListener('keydown', e => {
      if (e.key === 'c') $('handles').hidden = !$('handles').hidden;
      if (e.key === 's') saveCalibration();
    });
  }

  fetch('/mode').then(r => r.json()).then(m => {
    view.mode = m.mode;
    $('mode').textContent = m.mode === 'replay' ? 'replay of a finished run' : 'live swarm';
  });
  connect();
})();
