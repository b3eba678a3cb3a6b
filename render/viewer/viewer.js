// The ptnsb viewer's code, inlined into viewer.html (render/viewer/viewer.html.in). Plain
// JavaScript, one canvas for the plane and one for the formation-error plot. The data is the JSON
// of <script id="ptnsb-data"> (written by src/workflow/viewer.cpp; docs/outputs.md): the run's
// static facts, and its frames as little-endian typed arrays in base64. Everything from the run
// folder is shown through textContent or canvas text, never as HTML.
(function () {
  'use strict';

  // ---- data ---------------------------------------------------------------------------------
  const D = JSON.parse(document.getElementById('ptnsb-data').textContent);
  function bytes(b64) {
    const s = atob(b64);
    const out = new Uint8Array(s.length);
    for (let i = 0; i < s.length; ++i) out[i] = s.charCodeAt(i);
    return out;
  }
  const F = D.frames.count;     // frames kept
  const N = D.followers;        // followers
  const times = new Float64Array(bytes(D.frames.times).buffer);
  const leader = new Float64Array(bytes(D.frames.leader).buffer);    // F x 2
  const pos = new Float32Array(bytes(D.frames.positions).buffer);    // F x N x 2
  const err = new Float32Array(bytes(D.frames.errors).buffer);       // F x N
  const speed = new Float32Array(bytes(D.frames.speeds).buffer);     // F x N
  const flags = bytes(D.frames.flags);                               // F x N, bit 0: conflict
  // Robots that turn (trajectory.csv's heading, body_x, body_y): pos is the point the law steers,
  // q_i, and the disc is drawn about the body's axle point p_i, with a nose along the heading and
  // a dot at q_i. Without those columns the body is pos itself and nothing else changes.
  const robots = D.frames.bodies !== undefined;
  const body = robots ? new Float32Array(bytes(D.frames.bodies).buffer) : pos;       // F x N x 2
  const heading = robots ? new Float32Array(bytes(D.frames.headings).buffer) : null;  // F x N
  const names = D.names;
  const radii = D.radii;
  const offsets = D.offsets;        // null without scene.yaml
  // A formation that changes shape: delta_i at each frame's time, F x N x 2 (else offsets holds).
  const moving = D.frames.offsets !== undefined ? new Float32Array(bytes(D.frames.offsets).buffer) : null;
  const neighbours = D.neighbours;  // per follower: the agents it hears (-1 = leader), or null
  // A network (scene.yaml's `network:`): links[l] = [sender (-1 = leader), receiver] in links.csv's
  // order, the age up to which each link's value is fresh, and per frame the age of the value each
  // receiver holds (received.csv), F x L; null for a folder without received.csv.
  const links = D.links ? D.links.ends : null;
  const freshAge = D.links ? D.links.fresh_age : null;
  const L = links ? links.length : 0;
  const ages = D.frames.ages !== undefined ? new Float32Array(bytes(D.frames.ages).buffer) : null;
  const incoming = [];  // per follower: the links it receives over
  for (let i = 0; i < N; ++i) incoming.push([]);
  for (let l = 0; l < L; ++l) incoming[links[l][1]].push(l);
  function stale(f, l) { return ages !== null && ages[f * L + l] > freshAge[l] + 1e-9; }
  // The way-finding layer's ways (ways.csv): per frame, rows [wayStarts[f], wayStarts[f + 1]) of
  // wayAgents (the follower) and wayPoints (x, y): the corners still ahead of each follower that
  // is steered along a way, in order. null without ways.csv.
  const ways = D.frames.ways !== undefined ? D.frames.ways : null;
  const wayStarts = ways ? new Uint32Array(bytes(ways.starts).buffer) : null;
  const wayAgents = ways ? new Uint32Array(bytes(ways.agents).buffer) : null;
  const wayPoints = ways ? new Float32Array(bytes(ways.points).buffer) : null;
  function wayOf(f, i) {  // follower i's corners ahead in frame f, [[x, y], ...] (metres)
    const out = [];
    if (!ways) return out;
    for (let r = wayStarts[f]; r < wayStarts[f + 1]; ++r) {
      if (wayAgents[r] === i) out.push([wayPoints[2 * r], wayPoints[2 * r + 1]]);
    }
    return out;
  }
  const t0 = times[0], tEnd = times[F - 1];

  // ---- colours: the frames' and the video's (render/palette.hpp, written in by viewer.cpp) ----
  // Up to its 20 colours one each; beyond, the colour map by index, in 64 buckets drawn with one
  // path each, each the map's colour at its middle follower.
  const PALETTE = D.colours.palette;
  const MAP = D.colours.colour_map.map(h => [1, 3, 5].map(k => parseInt(h.substr(k, 2), 16)));
  function hex(rgb) { return '#' + rgb.map(v => v.toString(16).padStart(2, '0')).join(''); }
  function colourMap(x) {  // palette.hpp's colour_map(): linear between the anchors
    const at = Math.min(Math.max(x, 0), 1) * (MAP.length - 1), k = Math.floor(at);
    if (k + 1 >= MAP.length) return hex(MAP[MAP.length - 1]);
    const f = at - k;
    return hex(MAP[k].map((u, c) => Math.floor(u + (MAP[k + 1][c] - u) * f + 0.5)));
  }
  const BUCKETS = N <= PALETTE.length ? N : 64;
  const bucketColour = [];
  for (let b = 0; b < BUCKETS; ++b) {
    const middle = (Math.ceil(b * N / BUCKETS) + Math.ceil((b + 1) * N / BUCKETS) - 1) / 2;
    bucketColour.push(N <= PALETTE.length ? PALETTE[b] : colourMap(middle / (N - 1)));
  }
  const bucketOf = new Uint16Array(N);
  for (let i = 0; i < N; ++i) bucketOf[i] = N <= PALETTE.length ? i : Math.floor(i * BUCKETS / N);
  const members = [];
  for (let b = 0; b < BUCKETS; ++b) members.push([]);
  for (let i = 0; i < N; ++i) members[bucketOf[i]].push(i);
  const memberArrays = members.map(m => Uint32Array.from(m));
  function colourOf(i) { return bucketColour[bucketOf[i]]; }

  // ---- elements -----------------------------------------------------------------------------
  const $ = id => document.getElementById(id);
  const view = $('view'), plot = $('plot');
  const ctx = view.getContext('2d'), pctx = plot.getContext('2d');
  const scrub = $('scrub'), clock = $('clock'), playButton = $('play');
  const tip = $('tip'), info = $('info');
  const toggles = {};
  for (const k of ['trails', 'zones', 'targets', 'obstacles', 'links', 'safety', 'deadlocks', 'contacts', 'legend']) {
    toggles[k] = $('show-' + k);
  }
  // Trails of thousands of followers are unreadable and slow: off by default above 200; links
  // likewise above 400, and absent without a network.
  if (N > 200) toggles.trails.checked = false;
  if (L > 400) toggles.links.checked = false;
  if (L === 0) { toggles.links.checked = false; $('links-toggle').style.display = 'none'; }
  $('title').textContent = D.title;
  document.title = D.title + ' - ptnsb viewer';
  scrub.min = t0; scrub.max = tEnd; scrub.value = t0;

  // ---- state --------------------------------------------------------------------------------
  let frame = 0;          // the frame shown
  let simTime = t0;       // the simulated time of the clock (frame = last frame at or before it)
  let playing = false, rate = 1, lastTick = null;
  let selected = -1;
  let version = 1, drawnVersion = 0;  // changes asked for, and drawn (the test hook waits on it)
  const cam = { cx: 0, cy: 0, scale: 1 };  // world point at the canvas centre, pixels per metre
  const stats = { intervals: [], drawMs: [], last: null };

  function frameAt(t) {
    // the last frame whose time is at or before t (times are increasing)
    let lo = 0, hi = F - 1;
    if (t >= times[hi]) return hi;
    while (lo < hi) {
      const mid = (lo + hi + 1) >> 1;
      if (times[mid] <= t + 1e-9) lo = mid; else hi = mid - 1;
    }
    return lo;
  }
  function setTime(t, fromScrubber) {
    simTime = Math.min(Math.max(t, t0), tEnd);
    frame = frameAt(simTime);
    if (!fromScrubber) scrub.value = simTime;
    changed();
  }
  function changed() { ++version; }

  // ---- camera -------------------------------------------------------------------------------
  function resize() {
    const w = Math.max(200, window.innerWidth);
    const top = $('bar').getBoundingClientRect().height;
    const plotH = 150;
    const h = Math.max(200, window.innerHeight - top - plotH - 4);
    view.width = w; view.height = h; plot.width = w; plot.height = plotH;
    changed();
  }
  function fit() {
    const b = D.bounds;  // [xmin, ymin, xmax, ymax], every follower, the leader, obstacles
    const w = Math.max(b[2] - b[0], 1e-6), h = Math.max(b[3] - b[1], 1e-6);
    // the run between the legend (left) and the info box (right), where that leaves it half
    // the width or more; else right of the legend alone, or the whole width
    const legend = $('legend');
    let left = toggles.legend.checked ? legend.offsetLeft + legend.offsetWidth + 8 : 0;
    if (left > view.width / 2) left = 0;
    let right = view.width - info.offsetWidth - 16;
    if (right - left < view.width / 2) right = view.width;
    cam.scale = 0.92 * Math.min((right - left) / w, view.height / h);
    cam.cx = (b[0] + b[2]) / 2 - ((left + right) / 2 - view.width / 2) / cam.scale;
    cam.cy = (b[1] + b[3]) / 2;
    changed();
  }
  // world -> canvas pixel (y up in the world, down on the canvas)
  function px(x) { return view.width / 2 + (x - cam.cx) * cam.scale; }
  function py(y) { return view.height / 2 - (y - cam.cy) * cam.scale; }
  function worldX(p) { return cam.cx + (p - view.width / 2) / cam.scale; }
  function worldY(p) { return cam.cy - (p - view.height / 2) / cam.scale; }

  // ---- drawing ------------------------------------------------------------------------------
  function drawObstacles() {
    ctx.fillStyle = '#485468';
    for (const o of D.obstacles) {
      ctx.beginPath();
      if (o.type === 'circle') {
        ctx.arc(px(o.center[0]), py(o.center[1]), o.radius * cam.scale, 0, 2 * Math.PI);
        ctx.fill();
      } else {
        const p = o.points;
        ctx.moveTo(px(p[0][0]), py(p[0][1]));
        for (let k = 1; k < p.length; ++k) ctx.lineTo(px(p[k][0]), py(p[k][1]));
        if (o.type === 'segment') {
          ctx.strokeStyle = '#485468'; ctx.lineWidth = 3; ctx.stroke();
        } else {
          ctx.closePath(); ctx.fill();
        }
      }
    }
  }
  function drawTrails(f) {
    // the path of the disc's centre from the first frame (at most 200 followers) or the last 40
    // frames, with at most ~1500 points per follower
    const first = N <= 200 ? 0 : Math.max(0, f - 40);
    const stride = Math.max(1, Math.ceil((f - first) / 1500));
    ctx.lineWidth = 1.5;
    ctx.globalAlpha = 0.55;
    for (let b = 0; b < BUCKETS; ++b) {
      ctx.strokeStyle = bucketColour[b];
      ctx.beginPath();
      for (const i of memberArrays[b]) {
        let k = first;
        ctx.moveTo(px(body[(k * N + i) * 2]), py(body[(k * N + i) * 2 + 1]));
        for (k = first + stride; k < f; k += stride) {
          ctx.lineTo(px(body[(k * N + i) * 2]), py(body[(k * N + i) * 2 + 1]));
        }
        ctx.lineTo(px(body[(f * N + i) * 2]), py(body[(f * N + i) * 2 + 1]));
      }
      ctx.stroke();
    }
    ctx.globalAlpha = 1;
  }
  // ---- discs of crowds: written into a pixel layer --------------------------------------------
  // Canvas paths of thousands of arcs are slow to rasterise in software (about 150 ms for 10 000
  // in headless Chromium on 2 cores, measured); rectangles are not, and neither are pixels. Above
  // CROWD discs in view, discs are written into an ImageData layer, drawn with one drawImage.
  const CROWD = 1000;
  const layer = { canvas: document.createElement('canvas'), image: null, u32: null };
  function layerStart() {
    if (!layer.image || layer.image.width !== view.width || layer.image.height !== view.height) {
      layer.canvas.width = view.width; layer.canvas.height = view.height;
      layer.image = new ImageData(view.width, view.height);
      layer.u32 = new Uint32Array(layer.image.data.buffer);
    }
    layer.u32.fill(0);
  }
  function layerEnd() {
    layer.canvas.getContext('2d').putImageData(layer.image, 0, 0);
    ctx.drawImage(layer.canvas, 0, 0);
  }
  // a disc (inner < 0) or a ring (inner >= 0: the pixels between inner and r) of colour c (ABGR)
  function splat(x, y, r, inner, c) {
    const w = view.width, h = view.height, u32 = layer.u32;
    const y0 = Math.max(0, Math.ceil(y - r - 0.5)), y1 = Math.min(h - 1, Math.floor(y + r - 0.5));
    for (let row = y0; row <= y1; ++row) {
      const dy = row + 0.5 - y;
      const half = Math.sqrt(Math.max(0, r * r - dy * dy));
      const a = Math.max(0, Math.ceil(x - half - 0.5)), b = Math.min(w - 1, Math.floor(x + half - 0.5));
      if (a > b) continue;
      if (inner < 0 || Math.abs(dy) >= inner) { u32.fill(c, row * w + a, row * w + b + 1); continue; }
      const cut = Math.sqrt(inner * inner - dy * dy);
      const a2 = Math.min(b, Math.floor(x - cut - 0.5)), b2 = Math.max(a, Math.ceil(x + cut - 0.5));
      u32.fill(c, row * w + a, row * w + a2 + 1);
      u32.fill(c, row * w + b2, row * w + b + 1);
    }
  }
  function abgr(colour, alpha) {
    const probe = document.createElement('canvas').getContext('2d');
    probe.fillStyle = colour; probe.fillRect(0, 0, 1, 1);
    const d = probe.getImageData(0, 0, 1, 1).data;
    return ((Math.round(alpha * 255) << 24) | (d[2] << 16) | (d[1] << 8) | d[0]) >>> 0;
  }
  const bucketPixel = bucketColour.map(c => abgr(c, 1));
  const ZONE = 'rgba(90,90,110,0.6)', ZONE_PIXEL = abgr('rgb(90,90,110)', 0.6);
  const SAFETY = 'rgba(230,40,40,0.22)', SAFETY_PIXEL = abgr('rgb(230,40,40)', 0.22);
  // followers in view at frame f (with a margin of `reach` pixels), by their points p (pos, or
  // body for the discs)
  const visible = new Uint32Array(N);
  function inView(f, reach, p = pos) {
    let count = 0;
    for (let i = 0; i < N; ++i) {
      const x = px(p[(f * N + i) * 2]), y = py(p[(f * N + i) * 2 + 1]);
      if (x > -reach && y > -reach && x < view.width + reach && y < view.height + reach) visible[count++] = i;
    }
    return count;
  }
  // circles of radius r pixels around the followers `which` of frame f: filled or outlined
  let crowdFrame = false;  // this frame's discs go to the pixel layer (draw())
  function circles(f, which, count, r, filled, colour, pixel) {
    if (crowdFrame) {
      for (let k = 0; k < count; ++k) {
        const i = which[k];
        splat(px(pos[(f * N + i) * 2]), py(pos[(f * N + i) * 2 + 1]), r, filled ? -1 : Math.max(0, r - 1), pixel);
      }
      return;
    }
    ctx.beginPath();
    for (let k = 0; k < count; ++k) {
      const i = which[k];
      const x = px(pos[(f * N + i) * 2]), y = py(pos[(f * N + i) * 2 + 1]);
      ctx.moveTo(x + r, y);
      ctx.arc(x, y, r, 0, 2 * Math.PI);
    }
    if (filled) { ctx.fillStyle = colour; ctx.fill(); } else { ctx.strokeStyle = colour; ctx.lineWidth = 1; ctx.stroke(); }
  }
  function drawZones(f) {
    // the avoidance zone of radius R around every follower
    const r = D.R * cam.scale;
    circles(f, visible, inView(f, r), r, false, ZONE, ZONE_PIXEL);
  }
  function drawSafety(f) {
    // followers whose avoidance term is active (J_io != 0, trajectory.csv's `conflict`): their R
    // zone filled in red
    const r = D.R * cam.scale;
    const count = inView(f, r);
    let active = 0;
    for (let k = 0; k < count; ++k) if (flags[f * N + visible[k]] & 1) visible[active++] = visible[k];
    if (active) circles(f, visible, active, r, true, SAFETY, SAFETY_PIXEL);
  }
  function drawTargets(f) {
    if (!offsets) return;
    const lx = leader[f * 2], ly = leader[f * 2 + 1];
    const s = 5;
    const crowd = N > CROWD;  // crosses of thousands are slow to stroke: small squares then
    ctx.lineWidth = 1.5;
    for (let b = 0; b < BUCKETS; ++b) {
      ctx.beginPath();
      for (const i of memberArrays[b]) {
        const dx = moving ? moving[(f * N + i) * 2] : offsets[i][0];
        const dy = moving ? moving[(f * N + i) * 2 + 1] : offsets[i][1];
        const x = px(lx + dx), y = py(ly + dy);
        if (crowd) { ctx.rect(x - 1, y - 1, 2, 2); continue; }
        ctx.moveTo(x - s, y - s); ctx.lineTo(x + s, y + s);
        ctx.moveTo(x - s, y + s); ctx.lineTo(x + s, y - s);
      }
      if (crowd) { ctx.fillStyle = bucketColour[b]; ctx.fill(); } else { ctx.strokeStyle = bucketColour[b]; ctx.stroke(); }
    }
  }
  function drawFollowers(f) {
    // discs of radius r_i, at least 1.5 pixels
    let reach = 0;
    for (let i = 0; i < N; ++i) reach = Math.max(reach, radii[i]);
    const count = inView(f, Math.max(reach * cam.scale, 2), body);
    if (crowdFrame) {
      for (let k = 0; k < count; ++k) {
        const i = visible[k];
        splat(px(body[(f * N + i) * 2]), py(body[(f * N + i) * 2 + 1]), Math.max(radii[i] * cam.scale, 1.5), -1,
          bucketPixel[bucketOf[i]]);
      }
      return;
    }
    for (let b = 0; b < BUCKETS; ++b) {
      ctx.fillStyle = bucketColour[b];
      ctx.beginPath();
      for (const i of memberArrays[b]) {
        const x = px(body[(f * N + i) * 2]), y = py(body[(f * N + i) * 2 + 1]);
        const r = Math.max(radii[i] * cam.scale, 1.5);
        ctx.moveTo(x + r, y);
        ctx.arc(x, y, r, 0, 2 * Math.PI);
      }
      ctx.fill();
    }
  }
  // A point robot among robots that turn: its body is the point the law steers (l = 0), and it
  // has no heading to show.
  function isPoint(f, i) {
    const k = (f * N + i) * 2;
    return body[k] === pos[k] && body[k + 1] === pos[k + 1];
  }

  function drawNoses(f) {
    // robots that turn: a nose from the disc's centre to its rim along the heading (dark, so that
    // it reads on every colour) and a white dot in a dark ring at q_i; left out on discs under 3
    // pixels, where they would only blot the colour (zoom in to see them). One path each.
    let reach = 0;
    for (let i = 0; i < N; ++i) reach = Math.max(reach, radii[i]);
    const count = inView(f, reach * cam.scale, body);
    ctx.fillStyle = 'rgba(15,15,20,0.67)';
    ctx.beginPath();
    for (let k = 0; k < count; ++k) {
      const i = visible[k], r = radii[i] * cam.scale;
      if (r < 3 || isPoint(f, i)) continue;
      const x = px(body[(f * N + i) * 2]), y = py(body[(f * N + i) * 2 + 1]);
      const ux = Math.cos(heading[f * N + i]), uy = -Math.sin(heading[f * N + i]);  // y down
      const w = Math.min(Math.max(0.2 * r, 1.5), 3) / 2;
      ctx.moveTo(x - uy * w, y + ux * w); ctx.lineTo(x + r * ux - uy * w, y + r * uy + ux * w);
      ctx.lineTo(x + r * ux + uy * w, y + r * uy - ux * w); ctx.lineTo(x + uy * w, y - ux * w);
      ctx.closePath();
    }
    ctx.fill();
    ctx.beginPath();
    for (let k = 0; k < count; ++k) {
      const i = visible[k], r = radii[i] * cam.scale;
      if (r < 3 || isPoint(f, i)) continue;
      const x = px(pos[(f * N + i) * 2]), y = py(pos[(f * N + i) * 2 + 1]);
      const d = Math.min(Math.max(0.2 * r, 1.5), 3.5);
      ctx.moveTo(x + d, y);
      ctx.arc(x, y, d, 0, 2 * Math.PI);
    }
    ctx.fillStyle = '#fff'; ctx.fill();
    ctx.strokeStyle = 'rgba(15,15,20,0.9)'; ctx.lineWidth = 1; ctx.stroke();
  }
  function drawLeader(f) {
    const x = px(leader[f * 2]), y = py(leader[f * 2 + 1]), s = 7;
    ctx.fillStyle = '#141414';
    ctx.beginPath();
    ctx.moveTo(x, y - s); ctx.lineTo(x + s, y); ctx.lineTo(x, y + s); ctx.lineTo(x - s, y);
    ctx.closePath();
    ctx.fill();
  }
  // Contacts so far: a red cross where two followers touched, a red ring where a follower
  // touched an obstacle (contacts.csv's obstacle:k); counted as drawn, for the test hook.
  const contactMarks = { followers: 0, obstacles: 0 };
  function contactCross(x, y) {
    const s = 6;
    ctx.moveTo(x - s, y - s); ctx.lineTo(x + s, y + s);
    ctx.moveTo(x - s, y + s); ctx.lineTo(x + s, y - s);
  }
  function contactRing(x, y) { ctx.moveTo(x + 6, y); ctx.arc(x, y, 6, 0, 2 * Math.PI); }
  function drawContacts() {
    ctx.strokeStyle = '#e60000';
    ctx.lineWidth = 2.5;
    ctx.beginPath();
    for (const c of D.contacts) {
      if (c.t > simTime + 1e-9) break;  // sorted by time
      if (c.obstacle) { contactRing(px(c.x), py(c.y)); ++contactMarks.obstacles; }
      else { contactCross(px(c.x), py(c.y)); ++contactMarks.followers; }
    }
    ctx.stroke();
  }
  function drawDeadlocks() {
    ctx.fillStyle = '#f0a000';
    ctx.strokeStyle = '#7a4a00';
    ctx.lineWidth = 1;
    ctx.beginPath();
    for (const d of D.deadlocks) {
      if (d.t > simTime + 1e-9) break;  // sorted by time
      const k = frameAt(d.t), i = d.follower;
      if (i < 0 || i >= N) continue;
      const x = px(pos[(k * N + i) * 2]), y = py(pos[(k * N + i) * 2 + 1]), s = 8;
      ctx.moveTo(x, y - s); ctx.lineTo(x + s, y + s * 0.7); ctx.lineTo(x - s, y + s * 0.7);
      ctx.closePath();
    }
    ctx.fill();
    ctx.stroke();
  }
  // Every link of the network, sender to receiver: solid while its value is fresh, faint and
  // dashed once it is older than its delays and broadcast period allow (lost, out of range, out
  // of sight or not sent).
  function drawLinks(f) {
    const end = j => (j < 0 ? [px(leader[f * 2]), py(leader[f * 2 + 1])]
      : [px(pos[(f * N + j) * 2]), py(pos[(f * N + j) * 2 + 1])]);
    ctx.lineWidth = 1;
    for (const old of [false, true]) {
      ctx.strokeStyle = old ? 'rgba(90, 107, 125, 0.25)' : 'rgba(60, 80, 110, 0.75)';
      ctx.setLineDash(old ? [3, 4] : []);
      ctx.beginPath();
      for (let l = 0; l < L; ++l) {
        if (stale(f, l) !== old) continue;
        const a = end(links[l][0]), b = end(links[l][1]);
        ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]);
      }
      ctx.stroke();
    }
    ctx.setLineDash([]);
  }
  function drawSelection(f) {
    if (selected < 0) return;
    const i = selected;
    const x = px(pos[(f * N + i) * 2]), y = py(pos[(f * N + i) * 2 + 1]);
    ctx.strokeStyle = '#000';
    ctx.lineWidth = 1;
    if (neighbours) {
      ctx.setLineDash([4, 3]);
      ctx.beginPath();
      for (const j of neighbours[i]) {
        const nx = j < 0 ? px(leader[f * 2]) : px(pos[(f * N + j) * 2]);
        const ny = j < 0 ? py(leader[f * 2 + 1]) : py(pos[(f * N + j) * 2 + 1]);
        ctx.moveTo(x, y); ctx.lineTo(nx, ny);
      }
      ctx.stroke();
      ctx.setLineDash([]);
    }
    // Its planned way round the obstacles, from where it is through the corners ahead.
    const way = wayOf(f, i);
    if (way.length > 0) {
      ctx.strokeStyle = colourOf(i);
      ctx.lineWidth = 2;
      ctx.setLineDash([6, 4]);
      ctx.beginPath();
      ctx.moveTo(x, y);
      for (const [wx, wy] of way) ctx.lineTo(px(wx), py(wy));
      ctx.stroke();
      ctx.setLineDash([]);
      ctx.fillStyle = colourOf(i);
      for (const [wx, wy] of way) {
        ctx.beginPath();
        ctx.arc(px(wx), py(wy), 3, 0, 2 * Math.PI);
        ctx.fill();
      }
      ctx.strokeStyle = '#000';
    }
    ctx.lineWidth = 2;
    ctx.beginPath();
    const bx = px(body[(f * N + i) * 2]), by = py(body[(f * N + i) * 2 + 1]);  // the disc's centre
    ctx.arc(bx, by, Math.max(radii[i] * cam.scale, 3) + 4, 0, 2 * Math.PI);
    ctx.stroke();
  }
  function drawScaleBar() {
    // a bar of 1, 2 or 5 x 10^k metres, about a sixth of the width
    const target = view.width / 6 / cam.scale;
    const p = Math.pow(10, Math.floor(Math.log10(target)));
    const m = target / p >= 5 ? 5 : target / p >= 2 ? 2 : 1;
    const metres = m * p, len = metres * cam.scale;
    const x = 16, y = view.height - 16;
    ctx.strokeStyle = '#222'; ctx.fillStyle = '#222'; ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(x, y - 5); ctx.lineTo(x, y); ctx.lineTo(x + len, y); ctx.lineTo(x + len, y - 5);
    ctx.stroke();
    ctx.font = '12px system-ui, sans-serif';
    ctx.fillText(+metres.toPrecision(3) + ' m', x + len + 6, y);
  }
  function draw() {
    const start = performance.now();
    const f = frame;
    ctx.fillStyle = '#fafaf7';
    ctx.fillRect(0, 0, view.width, view.height);
    if (toggles.obstacles.checked) drawObstacles();
    if (toggles.links.checked) drawLinks(f);
    // Crowds: the zones and discs are written into one pixel layer, drawn over trails and targets.
    crowdFrame = inView(f, Math.max(D.R * cam.scale, 2)) > CROWD;
    if (crowdFrame) {
      if (toggles.trails.checked) drawTrails(f);
      if (toggles.targets.checked) drawTargets(f);
      layerStart();
    }
    if (toggles.safety.checked) drawSafety(f);
    if (toggles.zones.checked) drawZones(f);
    if (!crowdFrame) {
      if (toggles.trails.checked) drawTrails(f);
      if (toggles.targets.checked) drawTargets(f);
    }
    drawFollowers(f);
    if (crowdFrame) layerEnd();
    if (robots) drawNoses(f);
    drawLeader(f);
    if (toggles.deadlocks.checked) drawDeadlocks();
    contactMarks.followers = contactMarks.obstacles = 0;
    if (toggles.contacts.checked) drawContacts();
    drawSelection(f);
    drawScaleBar();
    drawPlot();
    clock.textContent = 't = ' + simTime.toFixed(3) + ' s  (frame ' + (f + 1) + '/' + F + ')';
    stats.drawMs.push(performance.now() - start);
    if (stats.drawMs.length > 600) stats.drawMs.shift();
  }

  // ---- the formation-error plot: max and median over followers, the selected one, a cursor ---
  const maxErr = new Float32Array(F), medErr = new Float32Array(F);
  {
    const tmp = new Float32Array(N);
    for (let k = 0; k < F; ++k) {
      let m = 0;
      for (let i = 0; i < N; ++i) { tmp[i] = err[k * N + i]; if (tmp[i] > m) m = tmp[i]; }
      maxErr[k] = m;
      tmp.sort();
      medErr[k] = N ? tmp[N >> 1] : 0;
    }
  }
  // The caption has a strip of its own above the curves' area, and the labels of the prescribed
  // times two rows below it, so that no curve runs over text and no label over another.
  const plotPad = { l: 52, r: 12, t: 22, b: 32 };
  let plotLayout = null;  // what drawPlot() last drew where (the test hook)
  let plotTop = 1e-3;
  for (let k = 0; k < F; ++k) plotTop = Math.max(plotTop, maxErr[k]);
  let plotLow = plotTop;
  for (let k = 0; k < F; ++k) if (medErr[k] > 0) plotLow = Math.min(plotLow, medErr[k]);
  const plotFloor = Math.max(plotLow / 2, plotTop * 1e-6, 1e-9);
  function plotX(t) { return plotPad.l + (t - t0) / Math.max(tEnd - t0, 1e-9) * (plot.width - plotPad.l - plotPad.r); }
  function plotY(e) {
    const v = Math.log10(Math.max(e, plotFloor));
    const a = Math.log10(plotFloor), b = Math.log10(plotTop);
    return plotPad.t + (b - v) / (b - a) * (plot.height - plotPad.t - plotPad.b);
  }
  function plotCurve(values, stride, colour) {
    pctx.strokeStyle = colour;
    pctx.beginPath();
    for (let k = 0; k < F; k += stride) {
      const x = plotX(times[k]), y = plotY(values(k));
      plotLayout.curveTop = Math.min(plotLayout.curveTop, y);
      plotLayout.curveBottom = Math.max(plotLayout.curveBottom, y);
      if (k === 0) pctx.moveTo(x, y); else pctx.lineTo(x, y);
    }
    pctx.stroke();
  }
  function drawPlot() {
    pctx.fillStyle = '#fff';
    pctx.fillRect(0, 0, plot.width, plot.height);
    pctx.font = '11px system-ui, sans-serif';
    pctx.fillStyle = '#444';
    pctx.strokeStyle = '#ccc';
    pctx.lineWidth = 1;
    for (let e = Math.pow(10, Math.ceil(Math.log10(plotFloor))); e <= plotTop * 1.0001; e *= 10) {
      const y = plotY(e);
      pctx.beginPath(); pctx.moveTo(plotPad.l, y); pctx.lineTo(plot.width - plotPad.r, y); pctx.stroke();
      pctx.fillText(e.toExponential(0) + ' m', 4, y + 4);
    }
    const layout = { area: [plotPad.l, plotPad.t, plot.width - plotPad.r, plot.height - plotPad.b],
      labels: [], caption: null, curveTop: Infinity, curveBottom: -Infinity };
    const box = (text, x, y) => {  // canvas box [x0, y0, x1, y1] of text drawn at (x, baseline y)
      const m = pctx.measureText(text);
      return [x, y - m.actualBoundingBoxAscent, x + m.width, y + m.actualBoundingBoxDescent];
    };
    // Prescribed times: each label right of its line in the first of two rows where it clears
    // the labels before it; else its short form ("2T"); else after the last label of a row.
    const rowY = [plot.height - plotPad.b + 13, plot.height - plotPad.b + 26], rowEnd = [-Infinity, -Infinity];
    for (const [k, label, short] of [[1, 't0+T', 'T'], [2, 't0+2T', '2T'], [3, 't0+3T', '3T']]) {
      const t = D.t0 + k * D.T;
      if (t > tEnd) continue;
      const x = plotX(t);
      pctx.beginPath(); pctx.moveTo(x, plotPad.t); pctx.lineTo(x, plot.height - plotPad.b); pctx.stroke();
      let placed = null;
      for (const text of [label, short]) {
        const w = pctx.measureText(text).width;
        const at = Math.min(x + 3, plot.width - 2 - w);
        const row = rowEnd.findIndex(end => at >= end + 4);
        if (row >= 0) { placed = [text, at, row]; break; }
      }
      if (!placed) {
        const row = rowEnd[0] <= rowEnd[1] ? 0 : 1;
        placed = [short, rowEnd[row] + 4, row];
      }
      const [text, at, row] = placed;
      pctx.fillText(text, at, rowY[row]);
      const b = box(text, at, rowY[row]);
      rowEnd[row] = b[2];
      layout.labels.push({ text, box: b });
    }
    const caption = 'formation error |' + (robots ? 'q_i' : 'p_i') +
      ' - p_L - delta_i|: max (black) and median (grey) over followers' +
      (selected >= 0 ? ', ' + names[selected] + ' (colour)' : '') + '; click to scrub';
    pctx.fillText(caption, plotPad.l, 14);
    layout.caption = box(caption, plotPad.l, 14);
    plotLayout = layout;
    const stride = Math.max(1, Math.floor(F / (plot.width * 2)));
    pctx.lineWidth = 1.5;
    plotCurve(k => medErr[k], stride, '#999');
    plotCurve(k => maxErr[k], stride, '#000');
    if (selected >= 0) plotCurve(k => err[k * N + selected], stride, colourOf(selected));
    const x = plotX(times[frame]);
    pctx.strokeStyle = '#d00'; pctx.lineWidth = 1.5;
    pctx.beginPath(); pctx.moveTo(x, 0); pctx.lineTo(x, plot.height); pctx.stroke();
  }

  // ---- follower under the pointer, and what is said about it ---------------------------------
  function followerAt(cx, cy) {
    const f = frame;
    let best = -1, bestD = Infinity;
    for (let i = 0; i < N; ++i) {  // the disc under the pointer, where it is drawn
      const dx = px(body[(f * N + i) * 2]) - cx, dy = py(body[(f * N + i) * 2 + 1]) - cy;
      const d = dx * dx + dy * dy;
      const reach = Math.max(radii[i] * cam.scale, 6);
      if (d <= reach * reach && d < bestD) { best = i; bestD = d; }
    }
    return best;
  }
  function agentName(j) { return j < 0 ? 'leader' : names[j]; }
  function describe(i) {
    const f = frame;
    let text = 'follower ' + names[i] + ' (#' + (i + 1) + ')\n' +
      'formation error ' + err[f * N + i].toPrecision(4) + ' m\n' +
      'speed |u| ' + speed[f * N + i].toPrecision(4) + ' m/s\n';
    if (robots) {  // trajectory.csv's heading counts whole turns (-11 rad and more): shown in (-pi, pi]
      const h = heading[f * N + i];
      text += 'heading ' + Math.atan2(Math.sin(h), Math.cos(h)).toFixed(3) + ' rad\n';
    }
    if (flags[f * N + i] & 1) text += 'avoidance active (a neighbour within R)\n';
    text += 'neighbours: ' + (neighbours ? (neighbours[i].length ? neighbours[i].map(agentName).join(', ') : 'none')
      : '(no scene.yaml)');
    if (ways) {  // the way-finding layer's way (ways.csv), drawn dashed when selected
      const way = wayOf(f, i);
      text += '\nway: ' + (way.length ? way.length + ' corner' + (way.length > 1 ? 's' : '') +
        ' ahead (dashed)' : 'straight to its target');
    }
    if (L > 0 && ages !== null) {  // what it holds of each sender, and how old (received.csv)
      text += '\nreceived (age):';
      for (const l of incoming[i]) {
        text += '\n  ' + agentName(links[l][0]) + ' ' + ages[f * L + l].toFixed(3) + ' s' +
          (stale(f, l) ? ' (stale)' : '');
      }
    }
    return text;
  }
  function describeRun() {
    const s = D.summary;
    const lines = [];
    const add = (label, v, unit) => {
      if (v === undefined || v === null) return;
      lines.push(label + ' ' + (typeof v === 'number' && !Number.isInteger(v) ? +v.toPrecision(4) : v) + (unit || ''));
    };
    add('status', s.status);
    add('followers', N);
    if (s.time_to_formation === null) lines.push('not formed (outside the convergence tolerance at the end)');
    add('formed at t =', s.time_to_formation, ' s');
    add('final formation error', s.formation_error_final, ' m');
    // summary.json counts follower pairs (contacts) and obstacles (obstacle_contacts) apart
    add('contacts between followers', s.contacts);
    add('contacts with obstacles', s.obstacle_contacts);
    add('deadlock events', s.deadlock_events);
    add('safety layer active in', s.safety_active_fraction === undefined ? undefined
      : (100 * s.safety_active_fraction).toFixed(2) + '%', ' of follower-samples');
    if (D.decimated) lines.push('frames: ' + F + ' of ' + D.recorded_samples + ' samples (decimated to fit ' + (D.limit_bytes / 1e6) + ' MB)');
    return lines.join('\n');
  }
  function updateInfo() { info.textContent = selected >= 0 ? describe(selected) : describeRun(); }

  // ---- the legend: every mark of the plane, each with a swatch drawn as the plane draws it -----
  function buildLegend() {
    const legend = $('legend');
    const SW = 14;
    function entry(parent, label, paint, colour) {
      const row = document.createElement('div');
      row.className = 'entry';
      const c = document.createElement('canvas');
      c.width = SW; c.height = SW;
      const g = c.getContext('2d');
      paint(g, SW / 2, SW / 2);
      if (colour) row.dataset.colour = colour;
      const text = document.createElement('span');
      text.textContent = label;
      row.append(c, text);
      parent.append(row);
      return row;
    }
    const disc = colour => (g, x, y) => { g.fillStyle = colour; g.beginPath(); g.arc(x, y, 5.5, 0, 2 * Math.PI); g.fill(); };
    const list = document.createElement('div');
    if (N <= PALETTE.length) {
      const followers = document.createElement('div');
      if (N > 10) followers.className = 'columns';
      followers.id = 'legend-followers';
      // column by column, as the frames' legend
      const rows = N > 10 ? Math.ceil(N / 2) : N;
      for (let r = 0; r < rows; ++r) {
        for (const i of N > 10 ? [r, r + rows] : [r]) {
          if (i < N) entry(followers, 'follower ' + names[i], disc(colourOf(i)), colourOf(i)).dataset.follower = i;
          else followers.append(document.createElement('div'));
        }
      }
      list.append(followers);
    } else {
      entry(list, 'followers 1..' + N + ' by index', (g) => {
        for (let x = 0; x < SW; ++x) { g.fillStyle = colourMap(x / (SW - 1)); g.fillRect(x, 2, 1, SW - 4); }
      });
    }
    entry(list, 'leader', (g, x, y) => {
      g.fillStyle = '#141414'; g.beginPath();
      g.moveTo(x, y - 6); g.lineTo(x + 6, y); g.lineTo(x, y + 6); g.lineTo(x - 6, y); g.closePath(); g.fill();
    });
    entry(list, 'target p_L + delta_i', (g, x, y) => {
      g.strokeStyle = '#555'; g.lineWidth = 1.5; g.beginPath();
      g.moveTo(x - 4, y - 4); g.lineTo(x + 4, y + 4); g.moveTo(x - 4, y + 4); g.lineTo(x + 4, y - 4); g.stroke();
    });
    entry(list, 'R zone', (g, x, y) => { g.strokeStyle = ZONE; g.beginPath(); g.arc(x, y, 6, 0, 2 * Math.PI); g.stroke(); });
    entry(list, 'avoidance active (d <= R)', (g, x, y) => { g.fillStyle = SAFETY; g.beginPath(); g.arc(x, y, 6.5, 0, 2 * Math.PI); g.fill(); });
    if (D.obstacles.length) entry(list, 'obstacle', (g) => { g.fillStyle = '#485468'; g.fillRect(2, 2, SW - 4, SW - 4); });
    entry(list, 'deadlock', (g, x, y) => {
      g.fillStyle = '#f0a000'; g.strokeStyle = '#7a4a00'; g.beginPath();
      g.moveTo(x, y - 6); g.lineTo(x + 6, y + 4.5); g.lineTo(x - 6, y + 4.5); g.closePath(); g.fill(); g.stroke();
    });
    const red = g => { g.strokeStyle = '#e60000'; g.lineWidth = 2; g.beginPath(); };
    entry(list, 'contact of two followers', (g, x, y) => { red(g); g.moveTo(x - 5, y - 5); g.lineTo(x + 5, y + 5); g.moveTo(x - 5, y + 5); g.lineTo(x + 5, y - 5); g.stroke(); });
    entry(list, 'contact with an obstacle', (g, x, y) => { red(g); g.arc(x, y, 5, 0, 2 * Math.PI); g.stroke(); });
    legend.append(list);
  }
  function updateLegend() { $('legend').style.display = toggles.legend.checked ? '' : 'none'; }

  // ---- events -------------------------------------------------------------------------------
  let drag = null;
  view.addEventListener('mousedown', e => {
    drag = { x: e.offsetX, y: e.offsetY, cx: cam.cx, cy: cam.cy, moved: false };
    view.classList.add('dragging');
  });
  window.addEventListener('mouseup', e => {
    if (drag && !drag.moved && e.target === view) {
      selected = followerAt(e.offsetX, e.offsetY);
      updateInfo();
      changed();
    }
    drag = null;
    view.classList.remove('dragging');
  });
  view.addEventListener('mousemove', e => {
    if (drag) {
      const dx = e.offsetX - drag.x, dy = e.offsetY - drag.y;
      if (Math.abs(dx) + Math.abs(dy) > 2) drag.moved = true;
      cam.cx = drag.cx - dx / cam.scale; cam.cy = drag.cy + dy / cam.scale;
      changed();
      return;
    }
    const i = followerAt(e.offsetX, e.offsetY);
    if (i < 0) { tip.style.display = 'none'; return; }
    tip.textContent = describe(i);
    tip.style.display = 'block';
    // beside the pointer, on the side where it fits
    const w = tip.offsetWidth, h = tip.offsetHeight;
    tip.style.left = (e.offsetX + 14 + w > view.width ? e.offsetX - 14 - w : e.offsetX + 14) + 'px';
    tip.style.top = (e.offsetY + 14 + h > view.height ? e.offsetY - 14 - h : e.offsetY + 14) + 'px';
  });
  view.addEventListener('mouseleave', () => { tip.style.display = 'none'; });
  view.addEventListener('wheel', e => {
    e.preventDefault();
    // zoom about the pointer: the world point under it stays under it
    const rect = view.getBoundingClientRect();
    const mx = e.clientX - rect.left, my = e.clientY - rect.top;
    const wx = worldX(mx), wy = worldY(my);
    cam.scale = Math.min(Math.max(cam.scale * Math.exp(-e.deltaY * 0.002), 1e-3), 1e7);
    cam.cx = wx - (mx - view.width / 2) / cam.scale;
    cam.cy = wy + (my - view.height / 2) / cam.scale;
    changed();
  }, { passive: false });
  plot.addEventListener('mousedown', e => {
    const t = t0 + (e.offsetX - plotPad.l) / (plot.width - plotPad.l - plotPad.r) * (tEnd - t0);
    setTime(t, false);
  });
  scrub.addEventListener('input', () => setTime(parseFloat(scrub.value), true));
  $('speed').addEventListener('change', e => { rate = parseFloat(e.target.value); });
  function setPlaying(on) {
    playing = on;
    if (playing && simTime >= tEnd) setTime(t0, false);
    playButton.innerHTML = playing ? '&#10073;&#10073;' : '&#9654;';
    lastTick = null;
    stats.last = null;
    changed();
  }
  playButton.addEventListener('click', () => setPlaying(!playing));
  $('fit').addEventListener('click', fit);
  for (const k in toggles) toggles[k].addEventListener('change', changed);
  toggles.legend.addEventListener('change', updateLegend);
  window.addEventListener('keydown', e => {
    if (e.key === ' ') { e.preventDefault(); setPlaying(!playing); }
    if (e.key === 'f') fit();
  });
  window.addEventListener('resize', () => { resize(); fit(); });

  function tick(now) {
    if (playing) {
      if (stats.last !== null) {
        stats.intervals.push(now - stats.last);
        if (stats.intervals.length > 600) stats.intervals.shift();
      }
      stats.last = now;
      if (lastTick !== null) {
        const t = simTime + (now - lastTick) / 1000 * rate;
        if (t < tEnd) setTime(t, false);
        else if ($('loop').checked) setTime(t0 + (t - tEnd) % Math.max(tEnd - t0, 1e-9), false);
        else { setTime(tEnd, false); setPlaying(false); }
      }
      lastTick = now;
    }
    if (drawnVersion !== version) {
      const v = version;
      draw();
      drawnVersion = v;
    }
    requestAnimationFrame(tick);
  }

  // ---- the test hook (read-only): tests/viewer/viewer_test.py -------------------------------
  window.ptnsbViewer = Object.freeze({
    /// canvas pixel (x, y) of world point (x, y) in metres, as drawn now
    project: (x, y) => [px(x), py(y)],
    /// pixels per metre now
    scale: () => cam.scale,
    time: () => simTime,
    frame: () => frame,
    frameTime: () => times[frame],
    frameCount: F,
    followerCount: N,
    /// the network's links (0 without one)
    linkCount: L,
    /// true when the last change (scrub, zoom, toggle, ...) has been drawn
    drawn: () => drawnVersion === version,
    /// rAF intervals while playing, and draw() durations, in ms (the last 600 of each)
    frameStats: () => ({ intervals: stats.intervals.slice(), drawMs: stats.drawMs.slice() }),
    playing: () => playing,
    /// follower i's position in the frame shown, in metres
    position: i => [pos[(frame * N + i) * 2], pos[(frame * N + i) * 2 + 1]],
    /// follower i's disc centre in the frame shown, in metres: its body p_i for a robot that
    /// turns, its position otherwise
    body: i => [body[(frame * N + i) * 2], body[(frame * N + i) * 2 + 1]],
    /// follower i's heading in the frame shown (rad), or null without robots that turn
    heading: i => (robots ? heading[frame * N + i] : null),
    selected: () => selected,
    /// follower i's planned way in the frame shown (ways.csv): its corners ahead, [[x, y], ...]
    /// in metres, drawn dashed from it when it is selected; [] when (7) steers it straight
    way: i => wayOf(frame, i),
    describe: i => describe(i),
    /// the info box's text now
    info: () => info.textContent,
    /// follower i's colour ("#rrggbb") as the plane and its trail draw it
    colour: i => colourOf(i),
    /// the contact marks drawn now: crosses between followers, rings at obstacles
    contactMarks: () => ({ followers: contactMarks.followers, obstacles: contactMarks.obstacles }),
    /// the plot as last drawn, in its canvas's pixels: the curves' area [x0, y0, x1, y1], the
    /// caption's box, each prescribed-time label {text, box}, the curves' highest and lowest y
    plotLayout: () => JSON.parse(JSON.stringify(plotLayout)),
  });

  buildLegend();
  updateInfo();
  resize();
  fit();
  setTime(t0, false);
  requestAnimationFrame(tick);
})();
