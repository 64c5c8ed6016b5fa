// The replay page of `deconflict run` (crates/deconflict-cli/src/replay.rs embeds the run as
// JSON in #replay-data). Vanilla JS on a 2D canvas, no network. `window.replay` is a small
// API for the browser tests (tests/browser/).
(function () {
  'use strict';

  var TAU = 2 * Math.PI;
  var PI = Math.PI;
  var HALF_PI = Math.PI / 2;
  // Colours by mode: 0 free, 1 constrained, 2 in conflict, 3 colliding (deconflict_sim::Mode).
  var MODE_COLORS = ['#4a7fb5', '#f2b134', '#f26b1d', '#c0162c'];
  var MODE_DARK = ['#23466e', '#8a5f00', '#8c3300', '#5c0010'];
  var MODE_NAMES = ['free (flies u_d)', 'constrained', 'in conflict', 'colliding'];
  var BAND_COLOR = '#8e1d8e';
  var CONE_FILL = 'rgba(142, 29, 142, 0.10)';
  var TRAIL_RGB = '90, 105, 125';
  var BACKGROUND = '#fbfbf8';
  var TRAIL_SECONDS = 4;
  var MAX_WEDGES = 24;

  // ---- data --------------------------------------------------------------------------
  var D = JSON.parse(document.getElementById('replay-data').textContent);
  var N = D.ids.length;
  var F = D.t.length;
  var T = Float64Array.from(D.t);
  var X = new Float64Array(F * N);
  var Y = new Float64Array(F * N);
  var H = new Float64Array(F * N);
  var U = new Float64Array(F * N);
  var UD = new Float64Array(F * N);
  var GP = new Float64Array(F * N);
  var GM = new Float64Array(F * N);
  var M = new Uint8Array(F * N);
  for (var f = 0; f < F; f++) {
    var st = D.state[f], co = D.control[f], mo = D.mode[f], base = f * N;
    for (var k = 0; k < N; k++) {
      X[base + k] = st[3 * k];
      Y[base + k] = st[3 * k + 1];
      H[base + k] = st[3 * k + 2];
      U[base + k] = co[4 * k];
      UD[base + k] = co[4 * k + 1];
      GP[base + k] = co[4 * k + 2];
      GM[base + k] = co[4 * k + 3];
      M[base + k] = mo.charCodeAt(k) - 48;
    }
  }
  D.state = D.control = D.mode = null; // decoded; let the parsed arrays go
  var RADIUS = Float64Array.from(D.radius);
  var SPEED = Float64Array.from(D.speed);
  var maxRadius = RADIUS.reduce(function (a, b) { return Math.max(a, b); }, 0);
  var slotOf = new Map();
  D.ids.forEach(function (id, k) { slotOf.set(id, k); });
  var t0 = F > 0 ? T[0] : 0;
  var tEnd = F > 0 ? T[F - 1] : 0;
  var frameDt = F > 1 ? (tEnd - t0) / (F - 1) : (D.dt * D.stride);

  // ---- state -------------------------------------------------------------------------
  var time = t0;
  var playing = false;
  var speed = 1;
  var selected = -1; // slot
  var view = { cx: 0, cy: 0, scale: 10 }; // world centre, CSS px per unit
  var dirty = true;
  var lastTs = null;
  var curX = new Float64Array(N), curY = new Float64Array(N), curH = new Float64Array(N);
  var curMode = new Uint8Array(N);
  var curFrame = 0;
  var overlay = null; // the selected vehicle's cones, as last drawn
  var stats = { draws: 0, drawMs: 0 };
  var fpsProbe = null;
  var errors = [];
  var layers = { paths: true, trails: true, vehicles: true }; // the benchmark switches them

  var canvas = document.getElementById('view');
  var ctx = canvas.getContext('2d');
  var plot = document.getElementById('plot');
  var plotCtx = plot.getContext('2d');
  var plotCache = null;
  var cssW = 1, cssH = 1;

  // ---- geometry: a port of deconflict::reference (cone.rs, union.rs, pair.rs) ----------
  var MERGE_TOLERANCE = 1e-12;
  var TIE_TOLERANCE = 1e-9;

  function wrapToTau(a) {
    if (a >= 0 && a < TAU) return a;
    var r = a % TAU;
    if (r < 0) r += TAU;
    return r >= TAU ? 0 : r;
  }
  function wrapToPi(a) {
    var r = wrapToTau(a);
    return r > PI ? r - TAU : r;
  }
  // Definition 2 with r = r_j − r_i and w = v_i − v_j (pair.rs, is_conflict).
  function isConflict(rx, ry, wx, wy, dsep) {
    if (rx * rx + ry * ry < dsep * dsep) return false;
    var closing = rx * wx + ry * wy;
    if (closing <= 0) return false;
    var miss = rx * wy - ry * wx;
    return miss * miss < dsep * dsep * (wx * wx + wy * wy);
  }
  // The heading cone of `o` seen from `s` ({x, y, h, v}), cone.rs heading_cone: arcs
  // [{lo, width}] in increasing lo.
  function headingCone(s, o, dsep) {
    var rx = o.x - s.x, ry = o.y - s.y;
    var distSq = rx * rx + ry * ry;
    var inside = distSq < dsep * dsep;
    var arcs = [];
    if (distSq === 0) return arcs;
    var ovx = o.v * Math.cos(o.h), ovy = o.v * Math.sin(o.h);
    function conflicting(wx, wy) {
      return inside ? rx * wx + ry * wy > 0 : isConflict(rx, ry, wx, wy, dsep);
    }
    if (s.v === 0) {
      if (conflicting(-ovx, -ovy)) arcs.push({ lo: 0, width: TAU });
      return arcs;
    }
    var dist = Math.sqrt(distSq);
    var alpha = inside ? HALF_PI : Math.asin(Math.min(dsep / dist, 1));
    if (s.v === o.v) {
      var delta = wrapToPi(Math.atan2(ry, rx) - o.h - PI);
      var lo = Math.max(delta - alpha, -HALF_PI);
      var hi = Math.min(delta + alpha, HALF_PI);
      if (hi > lo) arcs.push({ lo: wrapToTau(o.h + PI + 2 * lo), width: Math.min(2 * (hi - lo), TAU) });
      return arcs;
    }
    var ratio = o.v / s.v;
    var odx = Math.cos(o.h), ody = Math.sin(o.h);
    var rhx = rx / dist, rhy = ry / dist;
    var sa = Math.sin(alpha), ca = Math.cos(alpha);
    var crossings = [];
    [[ca, sa], [ca, -sa]].forEach(function (cs) {
      var ex = rhx * cs[0] - rhy * cs[1], ey = rhx * cs[1] + rhy * cs[0];
      var q = ratio * (ex * ody - ey * odx);
      if (Math.abs(q) <= 1) {
        var theta = Math.atan2(ey, ex), sq = Math.asin(q);
        crossings.push(wrapToTau(theta + sq), wrapToTau(theta + PI - sq));
      }
    });
    crossings.sort(function (a, b) { return a - b; });
    function conflictingAt(psi) {
      return conflicting(Math.cos(psi) * s.v - ovx, Math.sin(psi) * s.v - ovy);
    }
    if (crossings.length === 0) {
      if (conflictingAt(0)) arcs.push({ lo: 0, width: TAU });
      return arcs;
    }
    var n = crossings.length, flags = [];
    for (var i = 0; i < n; i++) {
      var a = crossings[i], b = i + 1 < n ? crossings[i + 1] : crossings[0] + TAU;
      flags.push(b > a && conflictingAt(0.5 * (a + b)));
    }
    if (flags.every(function (x) { return x; })) {
      arcs.push({ lo: 0, width: TAU });
      return arcs;
    }
    var firstOut = Math.max(flags.indexOf(false), 0);
    var runStart = null;
    for (var step = 1; step <= n; step++) {
      var j = (firstOut + step) % n;
      var start = crossings[j] + (j <= firstOut ? TAU : 0);
      if (flags[j]) {
        if (runStart === null) runStart = start;
      } else if (runStart !== null) {
        if (start > runStart) arcs.push({ lo: wrapToTau(runStart), width: Math.min(start - runStart, TAU) });
        runStart = null;
      }
    }
    arcs.sort(function (p, q2) { return p.lo - q2.lo; });
    return arcs;
  }
  // union.rs gammas_of_arcs: unites tagged arcs [{lo, width, nb}] around `heading`.
  function gammasOfArcs(heading, tagged) {
    var united = tagged.map(function (t) {
      var start = wrapToTau(t.lo - heading);
      return { start: start, end: start + t.width, startSource: t.nb, endSource: t.nb };
    });
    if (united.length === 0) {
      return { gp: PI, gm: PI, situation: 'clear', plus: null, minus: null, united: united };
    }
    united.sort(function (a, b) {
      return (a.start - b.start) || (a.end - b.end) || (a.startSource - b.startSource);
    });
    var out = [];
    united.forEach(function (arc) {
      var last = out[out.length - 1];
      if (last && arc.start <= last.end + MERGE_TOLERANCE) {
        if (arc.end > last.end) { last.end = arc.end; last.endSource = arc.endSource; }
      } else {
        out.push({ start: arc.start, end: arc.end, startSource: arc.startSource, endSource: arc.endSource });
      }
    });
    var swallowed = 0;
    while (swallowed + 1 < out.length) {
      var first = out[swallowed], lastI = out.length - 1;
      if (first.start + TAU > out[lastI].end + MERGE_TOLERANCE) break;
      if (first.end + TAU > out[lastI].end) {
        out[lastI].end = first.end + TAU;
        out[lastI].endSource = first.endSource;
      }
      swallowed++;
    }
    out = out.slice(swallowed);
    var last = out[out.length - 1], f0 = out[0];
    if (last.end - last.start >= TAU - MERGE_TOLERANCE) {
      return { gp: -PI, gm: PI, situation: 'surrounded', plus: last.endSource, minus: last.startSource, united: out };
    }
    if (last.end <= TAU) {
      return { gp: TAU - last.end, gm: f0.start, situation: 'free', plus: last.endSource, minus: f0.startSource, united: out };
    }
    var exitLeft = last.end - TAU, exitRight = TAU - last.start, single = out.length === 1;
    if (exitLeft <= exitRight + TIE_TOLERANCE) {
      var gapEnd = single ? last.start : f0.start, src = single ? last.startSource : f0.startSource;
      return { gp: -exitLeft, gm: gapEnd, situation: 'conflict-left', plus: last.endSource, minus: src, united: out };
    }
    var prev = single ? last : out[out.length - 2];
    var prevEnd = single ? last.end - TAU : prev.end;
    return { gp: TAU - prevEnd, gm: -exitRight, situation: 'conflict-right', plus: prev.endSource, minus: last.startSource, united: out };
  }
  // The cones and united bands of slot `i` in the states (xs, ys, hs): what
  // deconflict_sim::world_bands computes, with the pair separation r_i + r_j and the
  // run's sensing range. Bands are absolute (lo in [0, 2π), hi = lo + width), sorted.
  function conesOf(i, xs, ys, hs) {
    var own = { x: xs[i], y: ys[i], h: hs[i], v: SPEED[i] };
    var range = D.sensing_range;
    var tagged = [], cones = [], sensed = [];
    for (var j = 0; j < N; j++) {
      if (j === i) continue;
      var dx = xs[j] - own.x, dy = ys[j] - own.y, d2 = dx * dx + dy * dy;
      if (range !== null && !(d2 < range * range)) continue;
      var index = sensed.length;
      sensed.push(j);
      var arcs = headingCone(own, { x: xs[j], y: ys[j], h: hs[j], v: SPEED[j] }, RADIUS[i] + RADIUS[j]);
      if (arcs.length) cones.push({ slot: j, dist2: d2, arcs: arcs });
      arcs.forEach(function (a) { tagged.push({ lo: a.lo, width: a.width, nb: index }); });
    }
    var g = gammasOfArcs(own.h, tagged);
    var bands = g.united.map(function (a) {
      var lo = wrapToTau(own.h + a.start);
      return { lo: lo, hi: lo + (a.end - a.start), loBy: D.ids[sensed[a.startSource]], hiBy: D.ids[sensed[a.endSource]] };
    });
    bands.sort(function (a, b) { return (a.lo - b.lo) || (a.hi - b.hi); });
    function id(src) { return src === null ? null : D.ids[sensed[src]]; }
    return {
      slot: i, own: own, cones: cones, bands: bands, sensed: sensed.length,
      gammaPlus: g.gp, gammaMinus: g.gm, situation: g.situation,
      plusBy: id(g.plus), minusBy: id(g.minus),
    };
  }

  // ---- time --------------------------------------------------------------------------
  // Index of the last frame at or before t.
  function frameAt(t) {
    var lo = 0, hi = F - 1;
    if (F === 0) return 0;
    if (t >= T[hi]) return hi;
    while (lo < hi) {
      var mid = (lo + hi + 1) >> 1;
      if (T[mid] <= t) lo = mid; else hi = mid - 1;
    }
    return lo;
  }
  // Interpolated states at `time` into cur*; the mode is that of the frame at or before.
  function sample() {
    var f0 = frameAt(time);
    var f1 = Math.min(f0 + 1, F - 1);
    var a = f1 > f0 ? (time - T[f0]) / (T[f1] - T[f0]) : 0;
    a = Math.min(Math.max(a, 0), 1);
    var b0 = f0 * N, b1 = f1 * N;
    for (var k = 0; k < N; k++) {
      curX[k] = X[b0 + k] + a * (X[b1 + k] - X[b0 + k]);
      curY[k] = Y[b0 + k] + a * (Y[b1 + k] - Y[b0 + k]);
      curH[k] = H[b0 + k] + a * (H[b1 + k] - H[b0 + k]);
      curMode[k] = M[b0 + k];
    }
    curFrame = f0;
  }
  function setTime(t) {
    time = Math.min(Math.max(t, t0), tEnd);
    dirty = true;
  }

  // ---- view --------------------------------------------------------------------------
  function sx(x) { return (x - view.cx) * view.scale + cssW / 2; }
  function sy(y) { return cssH / 2 - (y - view.cy) * view.scale; }
  function fit() {
    var minX = Infinity, minY = Infinity, maxX = -Infinity, maxY = -Infinity;
    for (var i = 0; i < X.length; i++) {
      if (X[i] < minX) minX = X[i];
      if (X[i] > maxX) maxX = X[i];
      if (Y[i] < minY) minY = Y[i];
      if (Y[i] > maxY) maxY = Y[i];
    }
    D.goals.forEach(function (g) {
      if (g) { minX = Math.min(minX, g[0]); maxX = Math.max(maxX, g[0]); minY = Math.min(minY, g[1]); maxY = Math.max(maxY, g[1]); }
    });
    if (!isFinite(minX)) { minX = minY = -1; maxX = maxY = 1; }
    var pad = 2 * Math.max.apply(null, [1].concat(Array.from(RADIUS.slice(0, 1000))));
    minX -= pad; minY -= pad; maxX += pad; maxY += pad;
    view.cx = (minX + maxX) / 2;
    view.cy = (minY + maxY) / 2;
    view.scale = Math.min(cssW / (maxX - minX), cssH / (maxY - minY));
    dirty = true;
  }
  function resize() {
    var dpr = window.devicePixelRatio || 1;
    cssW = Math.max(canvas.clientWidth, 1);
    cssH = Math.max(canvas.clientHeight, 1);
    canvas.width = Math.round(cssW * dpr);
    canvas.height = Math.round(cssH * dpr);
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    dirty = true;
  }

  // ---- drawing -----------------------------------------------------------------------
  var buckets = [new Int32Array(N), new Int32Array(N), new Int32Array(N), new Int32Array(N)];
  var bucketLen = [0, 0, 0, 0];

  function draw() {
    var started = performance.now();
    sample();
    ctx.fillStyle = BACKGROUND;
    ctx.fillRect(0, 0, cssW, cssH);
    var big = N > 500;
    var asPixels = big && maxRadius * view.scale * (window.devicePixelRatio || 1) <= PIXEL_DISC_MAX;
    if (layers.paths) drawPaths(big);
    if (asPixels) {
      drawAsPixels();
    } else {
      if (layers.trails) drawTrails(big);
      if (layers.vehicles) drawVehicles(big);
    }
    overlay = null;
    if (selected >= 0) {
      overlay = conesOf(selected, curX, curY, curH);
      drawOverlay(overlay);
    }
    updatePanel();
    stats.draws++;
    stats.drawMs += performance.now() - started;
  }

  // Desired paths, goals and waypoints do not move: drawn once per view into a layer.
  var staticLayer = null;
  function drawPaths(big) {
    var key = [view.cx, view.cy, view.scale, canvas.width, canvas.height].join();
    if (!staticLayer || staticLayer.key !== key) {
      var c = staticLayer ? staticLayer.canvas : document.createElement('canvas');
      c.width = canvas.width; c.height = canvas.height;
      var lctx = c.getContext('2d');
      var dpr = window.devicePixelRatio || 1;
      lctx.setTransform(dpr, 0, 0, dpr, 0, 0);
      drawPathsOn(lctx, big);
      staticLayer = { key: key, canvas: c };
    }
    ctx.drawImage(staticLayer.canvas, 0, 0, cssW, cssH);
  }
  function drawPathsOn(ctx, big) {
    ctx.save();
    ctx.strokeStyle = 'rgba(120, 120, 120, 0.55)';
    ctx.lineWidth = 1;
    if (!big) ctx.setLineDash([4, 4]);
    ctx.beginPath();
    for (var k = 0; k < N; k++) {
      var p = D.paths[k];
      if (p) { ctx.moveTo(sx(p[0]), sy(p[1])); ctx.lineTo(sx(p[2]), sy(p[3])); }
    }
    ctx.stroke();
    ctx.setLineDash([]);
    // Goals: crosses; waypoints: small open circles.
    ctx.strokeStyle = '#2d6a4f';
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    var c = big ? 2.5 : 5;
    for (k = 0; k < N; k++) {
      var g = D.goals[k];
      if (g) {
        var gx = sx(g[0]), gy = sy(g[1]);
        ctx.moveTo(gx - c, gy - c); ctx.lineTo(gx + c, gy + c);
        ctx.moveTo(gx - c, gy + c); ctx.lineTo(gx + c, gy - c);
      }
    }
    ctx.stroke();
    ctx.beginPath();
    for (k = 0; k < N; k++) {
      var w = D.waypoints[k];
      for (var m = 0; m < w.length; m++) {
        var wx = sx(w[m][0]), wy = sy(w[m][1]);
        ctx.moveTo(wx + c * 0.7, wy);
        ctx.arc(wx, wy, c * 0.7, 0, TAU);
      }
    }
    ctx.stroke();
    ctx.restore();
  }

  // Fading trails: the last TRAIL_SECONDS, thinned to a few points per vehicle, one stroke
  // per age.
  function drawTrails(big) {
    var points = big ? 6 : 24;
    var back = Math.max(1, Math.round(TRAIL_SECONDS / frameDt / points));
    // Trail point s: the interpolated now (s = 0), then every `back` frames from the current.
    function trailFrame(s) { return s === 0 ? -1 : curFrame - (s - 1) * back; }
    ctx.lineWidth = big ? 1 : 1.5;
    for (var seg = 0; seg < points; seg++) {
      var fa = trailFrame(seg), fb = trailFrame(seg + 1);
      if (seg > 0 && fa <= 0) break;
      if (fb < 0) fb = 0;
      ctx.strokeStyle = 'rgba(' + TRAIL_RGB + ',' + (0.55 * (1 - seg / points)).toFixed(3) + ')';
      ctx.beginPath();
      var ba = fa * N, bb = fb * N;
      for (var k = 0; k < N; k++) {
        var ax = fa < 0 ? curX[k] : X[ba + k], ay = fa < 0 ? curY[k] : Y[ba + k];
        ctx.moveTo(sx(ax), sy(ay));
        ctx.lineTo(sx(X[bb + k]), sy(Y[bb + k]));
      }
      ctx.stroke();
    }
  }

  // Large runs seen from afar: discs (and heading markers) rasterised straight into a pixel
  // buffer, one image drawn per frame — a canvas path of 10^4 arcs costs far more.
  var PIXEL_DISC_MAX = 10; // device px
  var pixels = null; // {canvas, ctx, image, words}
  var MODE_WORDS = MODE_COLORS.map(word);
  var DARK_WORDS = MODE_DARK.map(word);
  function word(hex) {
    var v = parseInt(hex.slice(1), 16);
    // ImageData is RGBA in memory; little-endian words read ABGR.
    return ((255 << 24) | ((v & 255) << 16) | (v & 0xff00) | ((v >> 16) & 255)) >>> 0;
  }
  // Trail colours by age, opaque (pre-blended with the background).
  var TRAIL_WORDS = [0, 1, 2, 3, 4, 5].map(function (age) {
    var a = 0.55 * (1 - age / 6), rgb = TRAIL_RGB.split(',').map(Number), bg = parseInt(BACKGROUND.slice(1), 16);
    var bgc = [(bg >> 16) & 255, (bg >> 8) & 255, bg & 255];
    var c = rgb.map(function (v, i) { return Math.round(a * v + (1 - a) * bgc[i]); });
    return ((255 << 24) | (c[2] << 16) | (c[1] << 8) | c[0]) >>> 0;
  });
  function pixelLine(words, w, h, xa, ya, xb, yb, color) {
    var steps = Math.ceil(Math.max(Math.abs(xb - xa), Math.abs(yb - ya)));
    if (steps > 4096) return;
    for (var q = 0; q <= steps; q++) {
      var u = steps ? q / steps : 0;
      var px = Math.floor(xa + u * (xb - xa)), py = Math.floor(ya + u * (yb - ya));
      if (px >= 0 && px < w && py >= 0 && py < h) words[py * w + px] = color;
    }
  }
  function drawAsPixels() {
    var dpr = window.devicePixelRatio || 1;
    var w = canvas.width, h = canvas.height;
    if (!pixels || pixels.canvas.width !== w || pixels.canvas.height !== h) {
      var c = document.createElement('canvas');
      c.width = w; c.height = h;
      var cctx = c.getContext('2d');
      var image = cctx.createImageData(w, h);
      pixels = { canvas: c, ctx: cctx, image: image, words: new Uint32Array(image.data.buffer) };
    }
    var words = pixels.words;
    words.fill(0);
    if (layers.trails) {
      var back = Math.max(1, Math.round(TRAIL_SECONDS / frameDt / 6));
      for (var age = 5; age >= 0; age--) {
        var fa = age === 0 ? -1 : curFrame - (age - 1) * back, fb = curFrame - age * back;
        if (age > 0 && fa <= 0) continue;
        if (fb < 0) fb = 0;
        var ba = fa * N, bb = fb * N, tw = TRAIL_WORDS[age];
        for (var j = 0; j < N; j++) {
          var ax = fa < 0 ? curX[j] : X[ba + j], ay = fa < 0 ? curY[j] : Y[ba + j];
          pixelLine(words, w, h, sx(ax) * dpr, sy(ay) * dpr, sx(X[bb + j]) * dpr, sy(Y[bb + j]) * dpr, tw);
        }
      }
    }
    for (var k = 0; layers.vehicles && k < N; k++) {
      var r = RADIUS[k] * view.scale * dpr;
      var x = sx(curX[k]) * dpr, y = sy(curY[k]) * dpr;
      if (x + r < 0 || x - r >= w || y + r < 0 || y - r >= h) continue;
      var color = MODE_WORDS[curMode[k]];
      var rr = Math.max(r, 1.25);
      var x0 = Math.max(0, Math.floor(x - rr)), x1 = Math.min(w - 1, Math.ceil(x + rr));
      var y0 = Math.max(0, Math.floor(y - rr)), y1 = Math.min(h - 1, Math.ceil(y + rr));
      var r2 = rr * rr;
      for (var py = y0; py <= y1; py++) {
        var dy = py + 0.5 - y, row = py * w;
        for (var px = x0; px <= x1; px++) {
          var dx = px + 0.5 - x;
          if (dx * dx + dy * dy <= r2) words[row + px] = color;
        }
      }
      if (r >= 3) {
        var dark = DARK_WORDS[curMode[k]], c0 = Math.cos(curH[k]), s0 = -Math.sin(curH[k]);
        for (var q = 0; q <= r; q++) {
          var hx = Math.floor(x + q * c0), hy = Math.floor(y + q * s0);
          if (hx >= 0 && hx < w && hy >= 0 && hy < h) words[hy * w + hx] = dark;
        }
      }
    }
    pixels.ctx.putImageData(pixels.image, 0, 0);
    ctx.drawImage(pixels.canvas, 0, 0, cssW, cssH);
  }

  function drawVehicles(big) {
    bucketLen[0] = bucketLen[1] = bucketLen[2] = bucketLen[3] = 0;
    var margin = 4;
    for (var k = 0; k < N; k++) {
      var r = RADIUS[k] * view.scale, px = sx(curX[k]), py = sy(curY[k]);
      if (px + r < -margin || px - r > cssW + margin || py + r < -margin || py - r > cssH + margin) continue;
      var m = curMode[k];
      buckets[m][bucketLen[m]++] = k;
    }
    for (m = 0; m < 4; m++) {
      var list = buckets[m], len = bucketLen[m];
      if (!len) continue;
      ctx.fillStyle = MODE_COLORS[m];
      ctx.beginPath();
      for (var q = 0; q < len; q++) {
        k = list[q];
        var rr = RADIUS[k] * view.scale, x = sx(curX[k]), y = sy(curY[k]);
        if (rr < 1.25) {
          ctx.rect(x - 1.25, y - 1.25, 2.5, 2.5);
        } else {
          ctx.moveTo(x + rr, y);
          ctx.arc(x, y, rr, 0, TAU);
        }
      }
      ctx.fill();
      // Heading markers: centre to rim, and a rim outline for small runs.
      ctx.strokeStyle = MODE_DARK[m];
      ctx.lineWidth = 1.25;
      ctx.beginPath();
      for (q = 0; q < len; q++) {
        k = list[q];
        rr = RADIUS[k] * view.scale;
        if (rr < 3) continue;
        x = sx(curX[k]); y = sy(curY[k]);
        ctx.moveTo(x, y);
        ctx.lineTo(x + rr * Math.cos(curH[k]), y - rr * Math.sin(curH[k]));
        if (!big) { ctx.moveTo(x + rr, y); ctx.arc(x, y, rr, 0, TAU); }
      }
      ctx.stroke();
    }
  }

  // The heading-space picture around the selected vehicle (Figs. 2 and 9): each cone as a
  // light wedge, the united bands as thick arcs on a ring, the heading, γ± edges and the
  // neighbours that set each band edge.
  function drawOverlay(o) {
    var i = o.slot, cx = sx(curX[i]), cy = sy(curY[i]);
    var rr = RADIUS[i] * view.scale;
    var ring = Math.max(70, Math.min(3 * rr, 180));
    ctx.save();
    ctx.lineWidth = 1;
    ctx.strokeStyle = 'rgba(0,0,0,0.35)';
    ctx.beginPath();
    ctx.arc(cx, cy, ring, 0, TAU);
    ctx.stroke();
    // Wedges of the nearest cones (world angle a is screen angle −a: y points down).
    var cones = o.cones.slice().sort(function (a, b) { return a.dist2 - b.dist2; }).slice(0, MAX_WEDGES);
    ctx.fillStyle = CONE_FILL;
    cones.forEach(function (c) {
      c.arcs.forEach(function (a) {
        ctx.beginPath();
        ctx.moveTo(cx, cy);
        ctx.arc(cx, cy, ring, -a.lo, -(a.lo + a.width), true);
        ctx.closePath();
        ctx.fill();
      });
    });
    // Lines to the neighbours that set a band edge.
    var setters = new Set();
    o.bands.forEach(function (b) { setters.add(b.loBy); setters.add(b.hiBy); });
    ctx.strokeStyle = 'rgba(142, 29, 142, 0.45)';
    ctx.setLineDash([3, 3]);
    ctx.beginPath();
    setters.forEach(function (id) {
      var j = slotOf.get(id);
      ctx.moveTo(cx, cy);
      ctx.lineTo(sx(curX[j]), sy(curY[j]));
    });
    ctx.stroke();
    ctx.setLineDash([]);
    // United bands.
    ctx.strokeStyle = BAND_COLOR;
    ctx.lineWidth = 6;
    o.bands.forEach(function (b) {
      ctx.beginPath();
      ctx.arc(cx, cy, ring, -b.lo, -b.hi, true);
      ctx.stroke();
    });
    // Heading and the γ± edges.
    var h = curH[i];
    ctx.lineWidth = 2;
    ctx.strokeStyle = '#111';
    ctx.beginPath();
    ctx.moveTo(cx, cy);
    ctx.lineTo(cx + (ring + 10) * Math.cos(h), cy - (ring + 10) * Math.sin(h));
    ctx.stroke();
    ctx.font = '12px system-ui, sans-serif';
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    function tick(angle, label, color) {
      var c = Math.cos(angle), s = Math.sin(angle);
      ctx.strokeStyle = color;
      ctx.lineWidth = 2;
      ctx.beginPath();
      ctx.moveTo(cx + (ring - 10) * c, cy - (ring - 10) * s);
      ctx.lineTo(cx + (ring + 10) * c, cy - (ring + 10) * s);
      ctx.stroke();
      ctx.fillStyle = color;
      ctx.fillText(label, cx + (ring + 22) * c, cy - (ring + 22) * s);
    }
    if (o.situation !== 'clear') {
      tick(h - o.gammaPlus, 'γ⁺', '#1d4ed8');
      tick(h + o.gammaMinus, 'γ⁻', '#c2410c');
    }
    // Which neighbour sets each band edge.
    ctx.fillStyle = BAND_COLOR;
    o.bands.forEach(function (b) {
      [[b.lo, b.loBy], [b.hi, b.hiBy]].forEach(function (e) {
        var c = Math.cos(e[0]), s = Math.sin(e[0]);
        ctx.fillText(String(e[1]), cx + (ring - 16) * c, cy - (ring - 16) * s);
      });
    });
    // The vehicle itself, outlined.
    ctx.strokeStyle = '#111';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.arc(cx, cy, Math.max(rr, 4) + 2, 0, TAU);
    ctx.stroke();
    ctx.restore();
  }

  // ---- side panel --------------------------------------------------------------------
  function $(id) { return document.getElementById(id); }
  function fmt(v, d) { return (Math.abs(v) < 0.5 * Math.pow(10, -d) ? 0 : v).toFixed(d); }
  function deg(a) { return (a * 180 / PI).toFixed(1) + '°'; }

  function updatePanel() {
    var frameText = F ? 'frame ' + (curFrame + 1) + ' of ' + F : 'no frames';
    $('time').textContent = 't = ' + time.toFixed(2) + ' s of ' + tEnd.toFixed(2) + ' s · ' + frameText + ' · ' + speed + '×';
    var scrub = $('scrub');
    if (document.activeElement !== scrub) scrub.value = String(tEnd > t0 ? 1000 * (time - t0) / (tEnd - t0) : 0);
    $('play').textContent = playing ? '❚❚ pause' : '▶ play';
    var sel = $('selected');
    if (selected < 0) { sel.hidden = true; return; }
    sel.hidden = false;
    var k = selected, idx = curFrame * N + k, o = overlay;
    $('sel-title').textContent = 'vehicle ' + D.ids[k] + ': ' + MODE_NAMES[curMode[k]];
    $('sel-values').textContent =
      'recorded at t = ' + T[curFrame].toFixed(2) + ' s: u = ' + fmt(U[idx], 3) + ', u_d = ' + fmt(UD[idx], 3) +
      ' rad/s, γ⁺ = ' + fmt(GP[idx], 3) + ', γ⁻ = ' + fmt(GM[idx], 3) + ' rad';
    var note = o.sensed + ' sensed, ' + o.cones.length + ' with a cone' +
      (o.cones.length > MAX_WEDGES ? ' (the ' + MAX_WEDGES + ' nearest drawn as wedges)' : '') +
      '; cones now: ' + o.situation + ', γ⁺ = ' + fmt(o.gammaPlus, 3) + ' (set by ' + o.plusBy + '), γ⁻ = ' +
      fmt(o.gammaMinus, 3) + ' (set by ' + o.minusBy + ').';
    if (D.policy !== 'deconflict') note += ' Cones are Definition 2\'s (the paper\'s law); policy ' + D.policy + ' steers by its own rule.';
    $('sel-note').textContent = note;
    var rows = '<tr><th>band (heading)</th><th>cw edge by</th><th>ccw edge by</th></tr>';
    o.bands.forEach(function (b) {
      rows += '<tr><td>' + deg(b.lo) + ' … ' + deg(b.hi) + '</td><td>' + b.loBy + '</td><td>' + b.hiBy + '</td></tr>';
    });
    if (!o.bands.length) rows += '<tr><td colspan="3">no conflicting heading</td></tr>';
    $('sel-bands').innerHTML = rows;
    drawPlot();
  }

  // γ± (top) and u, u_d (bottom) of the selected vehicle over the run, a cursor at now.
  function drawPlot() {
    var w = plot.width, h = plot.height, k = selected;
    if (!plotCache || plotCache.slot !== k) {
      var off = document.createElement('canvas');
      off.width = w; off.height = h;
      var c = off.getContext('2d');
      c.fillStyle = '#fff';
      c.fillRect(0, 0, w, h);
      var half = h / 2, left = 34, right = w - 6;
      var xOf = function (t) { return left + (right - left) * (tEnd > t0 ? (t - t0) / (tEnd - t0) : 0); };
      var umax = D.u_max > 0 ? D.u_max : 1;
      var panels = [
        { top: 6, bottom: half - 8, lo: -PI, hi: PI, label: 'γ± rad', series: [[GP, '#1d4ed8', 'γ⁺'], [GM, '#c2410c', 'γ⁻']] },
        { top: half + 8, bottom: h - 14, lo: -1.15 * umax, hi: 1.15 * umax, label: 'rad/s', series: [[U, '#111', 'u'], [UD, '#888', 'u_d']] },
      ];
      c.font = '10px system-ui, sans-serif';
      panels.forEach(function (p) {
        var yOf = function (v) { return p.bottom - (p.bottom - p.top) * (Math.min(Math.max(v, p.lo), p.hi) - p.lo) / (p.hi - p.lo); };
        c.strokeStyle = '#ddd';
        c.beginPath();
        c.moveTo(left, yOf(0)); c.lineTo(right, yOf(0));
        c.rect(left, p.top, right - left, p.bottom - p.top);
        c.stroke();
        c.fillStyle = '#666';
        c.textAlign = 'right';
        c.fillText(p.hi.toFixed(2), left - 2, p.top + 8);
        c.fillText(p.lo.toFixed(2), left - 2, p.bottom);
        c.fillText(p.label, left - 2, (p.top + p.bottom) / 2 + 3);
        p.series.forEach(function (s, n) {
          c.strokeStyle = s[1];
          c.lineWidth = 1.2;
          c.setLineDash(n === 1 && p.lo !== -PI ? [3, 2] : []);
          c.beginPath();
          for (var f = 0; f < F; f++) {
            var x = xOf(T[f]), y = yOf(s[0][f * N + k]);
            if (f === 0) c.moveTo(x, y); else c.lineTo(x, y);
          }
          c.stroke();
          c.setLineDash([]);
          c.fillStyle = s[1];
          c.textAlign = 'left';
          c.fillText(s[2], right - 40 + 20 * n, p.top + 10);
        });
      });
      c.fillStyle = '#666';
      c.textAlign = 'center';
      c.fillText('t, s (' + t0.toFixed(0) + ' … ' + tEnd.toFixed(1) + ')', (left + right) / 2, h - 2);
      plotCache = { slot: k, canvas: off, xOf: xOf };
    }
    plotCtx.drawImage(plotCache.canvas, 0, 0);
    var x = plotCache.xOf(time);
    plotCtx.strokeStyle = 'rgba(200, 0, 0, 0.7)';
    plotCtx.lineWidth = 1;
    plotCtx.beginPath();
    plotCtx.moveTo(x, 0); plotCtx.lineTo(x, h);
    plotCtx.stroke();
  }

  function legend() {
    var items = MODE_COLORS.map(function (c, m) {
      return '<li><svg width="14" height="14"><circle cx="7" cy="7" r="6" fill="' + c + '"/></svg>' + MODE_NAMES[m] + '</li>';
    });
    items.push('<li><svg width="18" height="14"><line x1="1" y1="7" x2="17" y2="7" stroke="#888" stroke-dasharray="4 3"/></svg>desired path</li>');
    items.push('<li><svg width="18" height="14"><line x1="1" y1="7" x2="17" y2="7" stroke="rgb(' + TRAIL_RGB + ')" stroke-width="1.5"/></svg>trail (' + TRAIL_SECONDS + ' s)</li>');
    items.push('<li><svg width="14" height="14"><path d="M2 2L12 12M2 12L12 2" stroke="#2d6a4f" stroke-width="1.5"/></svg>goal</li>');
    items.push('<li><svg width="14" height="14"><circle cx="7" cy="7" r="4" fill="none" stroke="#2d6a4f" stroke-width="1.5"/></svg>waypoint</li>');
    items.push('<li><svg width="18" height="14"><path d="M2 12A10 10 0 0 1 16 12" fill="none" stroke="' + BAND_COLOR + '" stroke-width="4"/></svg>united band</li>');
    items.push('<li><svg width="14" height="14"><path d="M7 13L1 3A7 7 0 0 1 13 3Z" fill="' + CONE_FILL + '" stroke="#c9a"/></svg>one cone</li>');
    $('legend').innerHTML = items.join('');
    var facts = N + ' vehicles · policy ' + D.policy + ' · d_sep ' + D.d_sep + ' · u_max ' + D.u_max +
      ' rad/s · ε ' + D.epsilon + ' rad · sensing ' + (D.sensing_range === null ? 'all' : 'R = ' + D.sensing_range) +
      ' · ' + F + ' frames, every ' + (D.dt * D.stride).toPrecision(3) + ' s';
    $('name').textContent = D.name;
    $('facts').textContent = facts;
  }

  // ---- input -------------------------------------------------------------------------
  function setPlaying(on) {
    if (on && time >= tEnd) time = t0;
    playing = on && F > 1;
    lastTs = null;
    dirty = true;
  }
  function stepFrame(d) {
    setPlaying(false);
    var f = frameAt(time);
    if (d < 0 && T[f] < time) f += 1; // between frames: back to the one before
    setTime(T[Math.min(Math.max(f + d, 0), F - 1)]);
  }
  var SPEEDS = [0.125, 0.25, 0.5, 1, 2, 4, 8, 16];
  function changeSpeed(d) {
    var i = SPEEDS.indexOf(speed);
    speed = SPEEDS[Math.min(Math.max(i + d, 0), SPEEDS.length - 1)];
    $('speed').value = String(speed);
    dirty = true;
  }
  function pick(px, py) {
    var best = -1, bestD = Infinity;
    for (var k = 0; k < N; k++) {
      var dx = sx(curX[k]) - px, dy = sy(curY[k]) - py, d = dx * dx + dy * dy;
      var reach = Math.max(RADIUS[k] * view.scale, 6);
      if (d <= reach * reach && d < bestD) { best = k; bestD = d; }
    }
    return best;
  }
  function select(slot) {
    selected = slot;
    plotCache = null;
    dirty = true;
  }

  var drag = null;
  canvas.addEventListener('pointerdown', function (e) {
    drag = { x: e.offsetX, y: e.offsetY, cx: view.cx, cy: view.cy, moved: false };
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener('pointermove', function (e) {
    if (!drag) return;
    var dx = e.offsetX - drag.x, dy = e.offsetY - drag.y;
    if (!drag.moved && dx * dx + dy * dy < 9) return;
    drag.moved = true;
    canvas.classList.add('dragging');
    view.cx = drag.cx - dx / view.scale;
    view.cy = drag.cy + dy / view.scale;
    dirty = true;
  });
  canvas.addEventListener('pointerup', function (e) {
    if (drag && !drag.moved) select(pick(e.offsetX, e.offsetY));
    drag = null;
    canvas.classList.remove('dragging');
  });
  canvas.addEventListener('wheel', function (e) {
    e.preventDefault();
    var factor = Math.exp(-e.deltaY * 0.0015);
    var wx = view.cx + (e.offsetX - cssW / 2) / view.scale;
    var wy = view.cy - (e.offsetY - cssH / 2) / view.scale;
    view.scale = Math.min(Math.max(view.scale * factor, 1e-4), 1e5);
    view.cx = wx - (e.offsetX - cssW / 2) / view.scale;
    view.cy = wy + (e.offsetY - cssH / 2) / view.scale;
    dirty = true;
  }, { passive: false });
  window.addEventListener('keydown', function (e) {
    if (e.target && e.target.tagName === 'SELECT') return;
    switch (e.key) {
      case ' ': e.preventDefault(); setPlaying(!playing); break;
      case 'ArrowRight': e.preventDefault(); stepFrame(1); break;
      case 'ArrowLeft': e.preventDefault(); stepFrame(-1); break;
      case '+': case '=': changeSpeed(1); break;
      case '-': case '_': changeSpeed(-1); break;
      case '0': fit(); break;
      case 'Home': setPlaying(false); setTime(t0); break;
      case 'End': setPlaying(false); setTime(tEnd); break;
      case 'Escape': select(-1); break;
      default: return;
    }
  });
  function button(id, action) {
    $(id).addEventListener('click', function (e) { action(); e.currentTarget.blur(); });
  }
  button('play', function () { setPlaying(!playing); });
  button('back', function () { stepFrame(-1); });
  button('fwd', function () { stepFrame(1); });
  button('fit', fit);
  $('speed').addEventListener('change', function (e) { speed = Number(e.target.value); dirty = true; e.target.blur(); });
  $('scrub').addEventListener('input', function (e) {
    setPlaying(false);
    setTime(t0 + (tEnd - t0) * Number(e.target.value) / 1000);
  });
  window.addEventListener('resize', function () { resize(); });
  window.addEventListener('error', function (e) { errors.push(String(e.message)); });

  function tick(ts) {
    if (playing) {
      if (lastTs !== null) {
        time += (ts - lastTs) / 1000 * speed;
        if (time >= tEnd) {
          if (fpsProbe) time = t0; else { time = tEnd; playing = false; } // a measurement loops
        }
      }
      lastTs = ts;
      dirty = true;
    }
    if (fpsProbe) fpsProbe.stamps.push(ts);
    if (dirty) { dirty = false; draw(); }
    requestAnimationFrame(tick);
  }

  // ---- test API ----------------------------------------------------------------------
  window.replay = {
    data: { ids: D.ids, t: Array.from(T), radius: Array.from(RADIUS), speed: Array.from(SPEED), d_sep: D.d_sep, sensing_range: D.sensing_range },
    colors: { modes: MODE_COLORS.slice(), band: BAND_COLOR, background: BACKGROUND },
    frames: F,
    vehicles: N,
    errors: errors,
    time: function () { return time; },
    playing: function () { return playing; },
    play: function () { setPlaying(true); },
    pause: function () { setPlaying(false); },
    setTime: function (t) { setTime(t); draw(); dirty = false; },
    setSpeed: function (s) { speed = s; dirty = true; },
    frameAt: frameAt,
    // Recorded state of slot k at frame f: [x, y, heading, mode].
    stateAt: function (f, k) { var i = f * N + k; return [X[i], Y[i], H[i], M[i]]; },
    snapshot: function (f) {
      var rows = [];
      for (var k = 0; k < N; k++) rows.push([D.ids[k], X[f * N + k], Y[f * N + k], H[f * N + k], SPEED[k]]);
      return rows;
    },
    // CSS pixel of world point (x, y) in the canvas, and the canvas on the page.
    toCanvas: function (x, y) { return [sx(x), sy(y)]; },
    canvasRect: function () { var r = canvas.getBoundingClientRect(); return { x: r.left, y: r.top, width: r.width, height: r.height }; },
    view: function () { return { cx: view.cx, cy: view.cy, scale: view.scale }; },
    setView: function (cx, cy, scale) { view.cx = cx; view.cy = cy; view.scale = scale; draw(); dirty = false; },
    select: function (id) { select(id === null ? -1 : slotOf.get(id)); draw(); dirty = false; },
    selected: function () {
      if (dirty) { dirty = false; draw(); }
      return selected < 0 ? null : D.ids[selected]; },
    overlay: function () {
      if (dirty) { dirty = false; draw(); }
      return overlay && { id: D.ids[overlay.slot], bands: overlay.bands, gammaPlus: overlay.gammaPlus, gammaMinus: overlay.gammaMinus, situation: overlay.situation, ring: Math.max(70, Math.min(3 * RADIUS[overlay.slot] * view.scale, 180)) }; },
    // The JS bands of vehicle `id` at frame f, from the recorded states.
    bands: function (f, id) {
      var b = f * N;
      var r = conesOf(slotOf.get(id), X.subarray(b, b + N), Y.subarray(b, b + N), H.subarray(b, b + N));
      return { bands: r.bands.map(function (x) { return [x.lo, x.hi]; }), gammaPlus: r.gammaPlus, gammaMinus: r.gammaMinus, situation: r.situation };
    },
    // Frames per second over `seconds` of play (requestAnimationFrame timestamps) and the
    // mean cost of one draw.
    measureFps: function (seconds) {
      stats.draws = 0; stats.drawMs = 0;
      fpsProbe = { stamps: [] };
      setPlaying(true);
      return new Promise(function (resolve) {
        setTimeout(function () {
          var s = fpsProbe.stamps;
          fpsProbe = null;
          var span = s.length > 1 ? (s[s.length - 1] - s[0]) / 1000 : 0;
          resolve({ fps: span > 0 ? (s.length - 1) / span : 0, frames: s.length, draws: stats.draws, meanDrawMs: stats.draws ? stats.drawMs / stats.draws : 0 });
        }, seconds * 1000);
      });
    },
    layers: layers,
    ready: false,
  };

  legend();
  resize();
  fit();
  draw();
  dirty = false;
  window.replay.ready = true;
  requestAnimationFrame(tick);
})();
