// swarm-view's page: the run document from /api/run, then (live) its deltas from /api/events as
// server-sent events; or (replay) every frame at once and a time slider. The document's shape is
// written down in view/include/swarmnet/view/run_view.hpp. No library, no network beyond the view.
'use strict';
(function () {
  const NS = 'http://www.w3.org/2000/svg';
  const STATUS = ['active', 'arrived', 'lost', 'waiting'];
  const RELAXED = ['', 'neighbours', 'threats']; // the safety filter relaxed (a fix's element 7)
  const TRAIL = 60; // fixes per trail
  const $ = (id) => document.getElementById(id);
  const map = $('map');
  const el = (name, attrs, parent) => {
    const e = document.createElementNS(NS, name);
    for (const k in attrs) e.setAttribute(k, attrs[k]);
    if (parent) parent.appendChild(e);
    return e;
  };
  const colour = (id) => 'hsl(' + ((id * 137.508) % 360).toFixed(1) + ',68%,48%)';
  const fx = (v, d) => (v === null || v === undefined || !isFinite(v)) ? '–' : Number(v).toFixed(d);

  let doc = null;        // the run document
  let frame = null;      // the frame drawn
  let frames = 0;        // frames applied (tests read body[data-frames])
  let view = null;       // the map's viewBox {x, y, w, h}, y north up (drawn as -y)
  let unit = 1;          // [m] a glyph's size
  const uavEls = new Map();   // id -> {g, body, label, tip, trail, points[], heading}

  // ---- the scene: threats, Voronoi edges, routes, target, starts ----
  function sceneBounds() {
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    const add = (x, y, r) => { r = r || 0; x0 = Math.min(x0, x - r); y0 = Math.min(y0, y - r); x1 = Math.max(x1, x + r); y1 = Math.max(y1, y + r); };
    (doc.starts || []).forEach((p) => add(p[0], p[1]));
    if (doc.target) add(doc.target[0], doc.target[1], doc.target_radius);
    (doc.threats || []).forEach((t) => { if (t.track.length) add(t.track[0][1], t.track[0][2], t.r); });
    (doc.routes || []).forEach((r) => r.waypoints.forEach((p) => add(p[0], p[1])));
    if (!isFinite(x0)) { x0 = -10; y0 = -10; x1 = 10; y1 = 10; }
    return { x0, y0, x1, y1 };
  }

  function fit(b) {
    const m = 0.05 * Math.max(b.x1 - b.x0, b.y1 - b.y0, 1);
    view = { x: b.x0 - m, y: b.y0 - m, w: b.x1 - b.x0 + 2 * m, h: b.y1 - b.y0 + 2 * m };
    applyView();
  }

  function applyView() {
    map.setAttribute('viewBox', [view.x, -(view.y + view.h), view.w, view.h].map((v) => v.toFixed(3)).join(' '));
  }

  function threatAt(t, time) {
    if (time < t.t_on || (t.t_off !== null && time >= t.t_off)) return null;
    let c = t.track[0];
    for (const k of t.track) if (k[0] <= time) c = k;
    const dt = Math.max(0, time - c[0]);
    return [c[1] + c[3] * dt, c[2] + c[4] * dt];
  }

  function drawScene() {
    const b = sceneBounds();
    unit = Math.max(b.x1 - b.x0, b.y1 - b.y0, 1) / 160;
    if (!view) fit(b);
    const vor = $('voronoi'); vor.textContent = '';
    for (const e of doc.voronoi || []) el('line', { class: 'voronoi', x1: e[0], y1: -e[1], x2: e[2], y2: -e[3] }, vor);
    const marks = $('marks'); marks.textContent = '';
    (doc.starts || []).forEach((p) => el('circle', { class: 'start', cx: p[0], cy: -p[1], r: unit * 0.5 }, marks));
    if (doc.target) {
      el('circle', { class: 'target', cx: doc.target[0], cy: -doc.target[1], r: Math.max(doc.target_radius || 0, unit) }, marks);
      el('circle', { class: 'target', cx: doc.target[0], cy: -doc.target[1], r: unit * 0.6 }, marks);
    }
    const th = $('threats'); th.textContent = '';
    for (const t of doc.threats || []) {
      const g = el('g', { 'data-threat': t.id }, th);
      t.el = g;
      el('circle', { class: 'threat' + (t.added ? ' added' : ''), r: t.r }, g);
      const label = el('text', { class: 'threat-label', 'font-size': unit * 2.4, 'text-anchor': 'middle', dy: unit * 0.8 }, g);
      label.textContent = 'T' + t.id + (t.added ? ' @' + fx(t.t_on, 1) + ' s' : '');
    }
    drawRoutes(frame ? frame.t : 0);
    drawThreats(frame ? frame.t : 0);
  }

  function drawThreats(time) {
    for (const t of doc.threats || []) {
      if (!t.el) continue;
      const c = threatAt(t, time);
      if (!c) { t.el.setAttribute('display', 'none'); continue; }
      t.el.removeAttribute('display');
      t.el.setAttribute('transform', 'translate(' + c[0].toFixed(3) + ',' + (-c[1]).toFixed(3) + ')');
    }
  }

  let routeShown = null;
  function drawRoutes(time) {
    const rs = (doc.routes || []).filter((r) => doc.mode !== 'replay' || r.t <= time + 1e-9);
    const key = rs.map((r) => r.version).join(',');
    if (key === routeShown) return;
    routeShown = key;
    const g = $('routes'); g.textContent = '';
    rs.forEach((r, i) => {
      const last = i === rs.length - 1;
      el('polyline', { class: 'route' + (last ? '' : ' old'), points: r.waypoints.map((p) => p[0] + ',' + (-p[1])).join(' ') }, g);
      if (last) r.waypoints.forEach((p) => el('circle', { class: 'waypoint', cx: p[0], cy: -p[1], r: unit * 0.45 }, g));
    });
    const last = rs[rs.length - 1];
    $('route-version').textContent = last ? last.version.toString(16) + ' (' + rs.length + ')' : '–';
    $('route-version').dataset.count = rs.length;
  }

  // ---- the UAVs ----
  function uavEl(id) {
    let u = uavEls.get(id);
    if (u) return u;
    const trail = el('polyline', { class: 'trail', stroke: colour(id), 'data-trail': id }, $('trails'));
    const g = el('g', { class: 'uav', 'data-uav': id }, $('uavs'));
    const tip = el('title', {}, g);
    el('circle', { class: 'safety-ring', r: 2.4 * unit }, g); // shown when the safety filter changed the command
    const body = el('path', { d: 'M ' + 1.6 * unit + ' 0 L ' + -unit + ' ' + 0.9 * unit + ' L ' + -0.5 * unit + ' 0 L ' + -unit + ' ' + -0.9 * unit + ' Z', fill: colour(id) }, g);
    const label = el('text', { 'font-size': unit * 1.9, x: unit * 1.3, y: -unit * 1.2 }, g);
    label.textContent = id;
    u = { g, body, label, tip, trail, points: [], heading: 0 };
    uavEls.set(id, u);
    return u;
  }

  // The safety filter's mark of one fix: '' (the behaviours' own command), 'changed', or what it
  // relaxed when boxed in ('neighbours', 'threats'). A lost UAV flies no command.
  function safetyMark(s, change, relaxed) {
    if (s === 2) return '';
    if (relaxed === 1 || relaxed === 2) return RELAXED[relaxed];
    return change > 0 ? 'changed' : '';
  }

  // The mark on the UAV's group (data-safety, which view.css draws as a ring) and its tooltip.
  function drawSafety(u, id, mark, change) {
    let text = '';
    if (mark) {
      text = 'U' + id + ': the safety filter changed its command by ' + Number(change || 0).toPrecision(3) + ' m/s\u00b2';
      if (mark !== 'changed') text += ' (boxed in: relaxed the ' + (mark === 'threats' ? 'threats and neighbours' : 'neighbours') + ')';
    }
    if (mark) u.g.dataset.safety = mark; else delete u.g.dataset.safety;
    if (u.tip.textContent !== text) u.tip.textContent = text;
  }

  function drawFrame(f, jump) {
    frame = f;
    const seen = new Set();
    let lost = 0, filtered = 0;
    for (const a of f.uavs) {
      const [id, x, y, vx, vy, s, change, relaxed] = a;
      if (x === null || y === null) continue;
      seen.add(id);
      const u = uavEl(id);
      if (jump) u.points = [];
      const speed = Math.hypot(vx || 0, vy || 0);
      if (speed > 1e-3) u.heading = Math.atan2(-(vy || 0), vx || 0) * 180 / Math.PI;
      u.g.setAttribute('transform', 'translate(' + x.toFixed(3) + ',' + (-y).toFixed(3) + ') rotate(' + u.heading.toFixed(1) + ')');
      u.label.setAttribute('transform', 'rotate(' + (-u.heading).toFixed(1) + ')');
      u.g.dataset.x = x.toFixed(2);
      u.g.dataset.y = y.toFixed(2);
      u.g.dataset.status = STATUS[s] || 'waiting';
      const mark = safetyMark(s, change, relaxed);
      drawSafety(u, id, mark, change);
      if (mark) filtered++;
      u.g.removeAttribute('display');
      if (s === 2) lost++;
      if (s !== 2) {
        u.points.push(x.toFixed(2) + ',' + (-y).toFixed(2));
        if (u.points.length > TRAIL) u.points.shift();
      }
      u.trail.setAttribute('points', u.points.join(' '));
    }
    for (const [id, u] of uavEls) {
      if (!seen.has(id)) { u.g.setAttribute('display', 'none'); u.trail.setAttribute('points', ''); }
    }
    $('clock').textContent = fx(f.t, 2);
    $('tick').textContent = f.tick;
    $('lost-count').textContent = lost;
    $('filtered').textContent = filtered;
    const arrived = f.uavs.filter((a) => a[5] === 1).length;
    $('arrived').textContent = arrived + ' / ' + (doc.uav_count || f.uavs.length);
    drawThreats(f.t);
    drawRoutes(f.t);
    drawHits(f.t);
    if ($('follow').checked) follow(f);
    frames++;
    document.body.dataset.frames = frames;
    plotsDirty = true;
  }

  function follow(f) {
    let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
    for (const a of f.uavs) { if (a[5] === 2) continue; x0 = Math.min(x0, a[1]); x1 = Math.max(x1, a[1]); y0 = Math.min(y0, a[2]); y1 = Math.max(y1, a[2]); }
    if (!isFinite(x0)) return;
    const w = Math.max(x1 - x0, y1 - y0, unit * 40) * 1.6;
    view = { x: (x0 + x1) / 2 - w / 2, y: (y0 + y1) / 2 - w / 2, w, h: w };
    applyView();
  }

  // ---- hits and events ----
  let hitsDrawn = -1;
  function drawHits(time) {
    const g = $('hits');
    const list = (doc.hits || []).filter((h) => doc.mode !== 'replay' || h.t <= time + 1e-9);
    const flashing = list.filter((h) => time - h.t < 1.5);
    const key = list.length * 1000 + flashing.length;
    if (key === hitsDrawn && flashing.length === 0) return;
    hitsDrawn = key;
    g.textContent = '';
    for (const h of list) {
      const s = unit * 0.9;
      el('path', { class: 'hit-mark', d: 'M ' + (h.x - s) + ' ' + (-h.y - s) + ' l ' + 2 * s + ' ' + 2 * s + ' m 0 ' + -2 * s + ' l ' + -2 * s + ' ' + 2 * s }, g);
    }
    for (const h of flashing) {
      const age = Math.max(0, time - h.t);
      el('circle', { class: 'hit', cx: h.x, cy: -h.y, r: unit * (1.5 + 6 * age), 'stroke-opacity': (1 - age / 1.5).toFixed(2), 'data-hit': h.uav }, g);
    }
    $('hit-count').textContent = list.length;
  }

  function listEvents() {
    const ol = $('event-list'); ol.textContent = '';
    const items = [];
    (doc.routes || []).forEach((r) => items.push([r.t, 'route ' + r.version.toString(16) + ': ' + r.reason, 'route']));
    (doc.threats || []).filter((t) => t.added).forEach((t) => items.push([t.t_on, 'T' + t.id + ' appeared', 'threat']));
    (doc.threats || []).filter((t) => t.t_off !== null).forEach((t) => items.push([t.t_off, 'T' + t.id + ' gone', 'threat']));
    (doc.hits || []).forEach((h) => items.push([h.t, h.kind.replace('_', ' ') + ': U' + h.uav + (h.kind === 'collision' ? ' and U' : ' in T') + h.other, 'hit']));
    (doc.faults || []).forEach((f) => items.push([f.t, f.kind + (f.uav ? ' U' + f.uav : ''), 'fault']));
    items.sort((a, b) => a[0] - b[0]);
    for (const [t, text, cls] of items) {
      const li = document.createElement('li');
      li.className = cls;
      li.textContent = fx(t, 2) + ' s  ' + text;
      ol.appendChild(li);
    }
  }

  // ---- the plots over time ----
  let plotsDirty = true;
  const PLOTS = [['arrived', null], ['order', [-1, 1]], ['safety', [0, 1]], ['union', [0, 1]], ['connectivity', [0, 1]],
                 ['min_separation', null], ['min_clearance', null]];
  function drawPlots() {
    if (!plotsDirty || !doc || !doc.timeline) return;
    plotsDirty = false;
    const tl = doc.timeline;
    const ts = tl.t || [];
    const tmax = Math.max(doc.mode === 'replay' ? ts[ts.length - 1] || 1 : (frame ? frame.t : 1), 1e-6);
    for (const [name, range] of PLOTS) {
      const svg = $('plot-' + name);
      if (!svg) continue;
      const W = 300, H = 70;
      svg.setAttribute('viewBox', '0 0 ' + W + ' ' + H);
      svg.setAttribute('preserveAspectRatio', 'none');
      svg.textContent = '';
      const ys = tl[name] || [];
      let lo = range ? range[0] : Infinity, hi = range ? range[1] : -Infinity;
      if (!range) {
        for (const v of ys) if (v !== null) { lo = Math.min(lo, v); hi = Math.max(hi, v); }
        if (name === 'arrived') { lo = 0; hi = Math.max(hi, doc.uav_count || 1); }
        if (name === 'min_separation' && doc.collision_radius) lo = Math.min(lo, doc.collision_radius);
        if (name === 'min_clearance') lo = Math.min(lo, 0);
        if (!isFinite(lo)) { lo = 0; hi = 1; }
        if (hi - lo < 1e-9) hi = lo + 1;
      }
      const X = (t) => (t / tmax * (W - 2) + 1).toFixed(1);
      const Y = (v) => (H - 1 - (v - lo) / (hi - lo) * (H - 12)).toFixed(1);
      let d = '', pen = false;
      // at most ~600 points a line
      const step = Math.max(1, Math.floor(ys.length / 600));
      for (let i = 0; i < ys.length; i += step) {
        const v = ys[i];
        if (v === null || ts[i] === null) { pen = false; continue; }
        d += (pen ? ' L ' : ' M ') + X(ts[i]) + ' ' + Y(v);
        pen = true;
      }
      if (d) el('path', { class: 'line', d: d }, svg);
      const ref = name === 'min_separation' ? doc.collision_radius : (name === 'min_clearance' ? 0 : null);
      if (ref !== null && ref !== undefined && ref >= lo && ref <= hi) el('line', { class: 'ref', x1: 0, x2: W, y1: Y(ref), y2: Y(ref) }, svg);
      if (frame && doc.mode === 'replay') el('line', { class: 'now', x1: X(frame.t), x2: X(frame.t), y1: 0, y2: H }, svg);
      const last = ys.length ? ys[ys.length - 1] : null;
      const txt = el('text', { x: W - 3, y: 10, 'text-anchor': 'end' }, svg);
      txt.textContent = (doc.mode === 'replay' ? '' : 'now ') + fx(last, name === 'arrived' ? 0 : 3) + '   [' + fx(lo, 2) + ', ' + fx(hi, 2) + ']';
      svg.dataset.points = ys.length;
    }
  }

  // ---- documents and deltas ----
  function header() {
    $('scenario').textContent = doc.scenario + ' (' + doc.clock + ', ' + doc.uav_count + ' UAVs)';
    $('mode').textContent = doc.mode;
    $('mode').className = 'badge ' + doc.mode;
    document.body.dataset.mode = doc.mode;
    $('phase').textContent = doc.phase + (doc.phase === 'finished' ? (doc.success ? ': success' : ': failed') : '');
  }

  function load(d) {
    doc = d;
    view = null;
    routeShown = null;
    hitsDrawn = -1;
    uavEls.clear();
    $('trails').textContent = '';
    $('uavs').textContent = '';
    header();
    drawScene();
    listEvents();
    if (doc.frame) drawFrame(doc.frame, true);
    plotsDirty = true;
  }

  function apply(m) {
    if (m.reset) { load(m); return; }
    if (!doc) return;
    let scene = false, events = false;
    for (const k of ['threats', 'routes', 'voronoi']) if (k in m) { doc[k] = m[k]; scene = true; }
    if (m.hits) { doc.hits = doc.hits.concat(m.hits); events = true; }
    if (m.faults) { doc.faults = doc.faults.concat(m.faults); events = true; }
    if (m.timeline) {
      if (m.timeline_reset) doc.timeline = m.timeline;
      else for (const k in m.timeline) doc.timeline[k] = (doc.timeline[k] || []).concat(m.timeline[k]);
      plotsDirty = true;
    }
    if ('phase' in m) { doc.phase = m.phase; doc.success = m.success; header(); }
    if (scene) { routeShown = null; drawScene(); events = true; }
    if (events) listEvents();
    if (m.frame) drawFrame(m.frame, false);
  }

  function live() {
    const src = new EventSource('api/events');
    src.onopen = () => { $('link').textContent = 'connected'; $('link').className = 'badge live'; };
    src.onerror = () => { $('link').textContent = 'reconnecting'; $('link').className = 'badge down'; };
    src.onmessage = (e) => { try { apply(JSON.parse(e.data)); } catch (err) { console.error(err); } };
  }

  // ---- replay ----
  let playing = false, playT = 0, lastNow = 0;
  function replay() {
    const bar = $('replay-bar'); bar.hidden = false;
    const slider = $('slider');
    slider.max = Math.max(0, doc.frames.length - 1);
    slider.value = slider.max;
    const show = (i, jump) => { const f = doc.frames[i]; if (f) { drawFrame(f, jump); } };
    slider.addEventListener('input', () => { playing = false; $('play').textContent = 'play'; show(+slider.value, true); });
    $('play').addEventListener('click', () => {
      playing = !playing;
      $('play').textContent = playing ? 'pause' : 'play';
      if (playing) {
        if (+slider.value >= doc.frames.length - 1) { slider.value = 0; show(0, true); }
        playT = doc.frames[+slider.value].t; lastNow = performance.now();
        requestAnimationFrame(step);
      }
    });
    const step = (now) => {
      if (!playing) return;
      playT += (now - lastNow) / 1000 * parseFloat($('speed').value);
      lastNow = now;
      let i = +slider.value;
      while (i + 1 < doc.frames.length && doc.frames[i + 1].t <= playT) i++;
      if (i !== +slider.value) { slider.value = i; show(i, false); }
      if (i >= doc.frames.length - 1) { playing = false; $('play').textContent = 'play'; return; }
      requestAnimationFrame(step);
    };
    show(+slider.value, true);
  }

  // ---- pan and zoom ----
  function mapPoint(ev) {
    const r = map.getBoundingClientRect();
    const s = Math.max(view.w / r.width, view.h / r.height);
    const cx = view.x + view.w / 2 + (ev.clientX - r.left - r.width / 2) * s;
    const cy = view.y + view.h / 2 - (ev.clientY - r.top - r.height / 2) * s;
    return [cx, cy, s];
  }
  map.addEventListener('wheel', (ev) => {
    if (!view) return;
    ev.preventDefault();
    const [px, py] = mapPoint(ev);
    const k = Math.exp(ev.deltaY * 0.0015);
    view = { x: px - (px - view.x) * k, y: py - (py - view.y) * k, w: view.w * k, h: view.h * k };
    $('follow').checked = false;
    applyView();
  }, { passive: false });
  let drag = null;
  map.addEventListener('pointerdown', (ev) => { if (!view) return; drag = [ev.clientX, ev.clientY, view.x, view.y, mapPoint(ev)[2]]; map.classList.add('dragging'); map.setPointerCapture(ev.pointerId); });
  map.addEventListener('pointermove', (ev) => {
    if (!drag) return;
    view.x = drag[2] - (ev.clientX - drag[0]) * drag[4];
    view.y = drag[3] + (ev.clientY - drag[1]) * drag[4];
    $('follow').checked = false;
    applyView();
  });
  const endDrag = () => { drag = null; map.classList.remove('dragging'); };
  map.addEventListener('pointerup', endDrag);
  map.addEventListener('pointercancel', endDrag);
  map.addEventListener('dblclick', () => doc && fit(sceneBounds()));
  $('fit').addEventListener('click', () => doc && fit(sceneBounds()));
  $('show-voronoi').addEventListener('change', (e) => map.classList.toggle('no-voronoi', !e.target.checked));
  $('show-labels').addEventListener('change', (e) => map.classList.toggle('no-labels', !e.target.checked));

  setInterval(drawPlots, 200);

  fetch('api/run').then((r) => r.json()).then((d) => {
    if (d && d.mode === 'replay') { load(d); replay(); drawPlots(); }
    else live(); // the stream's first message is the whole document
  }).catch((err) => { $('scenario').textContent = 'cannot load the run: ' + err; });
})();
