// evasolve animation page: plays the solved motion held in the page's data block.
// Plain JavaScript on 2-D canvases; no library and no network.
(function () {
  'use strict';

  var started = performance.now();
  var D = JSON.parse(document.getElementById('evasolve-data').textContent);
  if (D.format !== 'evasolve-animation' || D.version !== 1) {
    throw new Error('unknown data block ' + D.format + ' version ' + D.version);
  }

  // ---------------------------------------------------------------------------------------------
  // Data.

  /** Decodes a series (little-endian f32, or f64 where its dtype says so, in base64). */
  function decode(s) {
    var bin = atob(s.data);
    var wide = s.dtype === 'f64', width = wide ? 8 : 4;
    var n = bin.length / width;
    var bytes = new Uint8Array(bin.length);
    for (var i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    var view = new DataView(bytes.buffer);
    var out = wide ? new Float64Array(n) : new Float32Array(n);
    for (var k = 0; k < n; k++) out[k] = wide ? view.getFloat64(8 * k, true) : view.getFloat32(4 * k, true);
    var want = s.shape.reduce(function (a, b) { return a * b; }, 1);
    if (n !== want) throw new Error('series of ' + n + ' values, shape ' + s.shape.join('x'));
    return out;
  }

  var model = D.model;
  var nv = model.dofs.length;
  var nb = model.bodies.length;
  var time = decode(D.series.time);
  var N = time.length;
  var Q = decode(D.series.q);
  var TAU = decode(D.series.tau);
  // The muscles' efforts tau + suit (the rigid-body torques for a block without them).
  var EFFORT = D.series.effort ? decode(D.series.effort) : TAU;
  var EE = decode(D.series.ee);
  var TARGET = decode(D.series.target);
  var opt = D.optional || {};
  var REPLAYED = opt.replayed_ee ? decode(opt.replayed_ee) : null;
  var BASE_FORCE = opt.base_force ? decode(opt.base_force) : null;
  // The contacts' forces (the world's on each held link), all on one scale.
  var CONTACTS = (opt.contacts || []).map(function (c) { return { link: c.link, frame: c.frame, force: decode(c.force) }; });
  var contactMax = 0;
  CONTACTS.forEach(function (c) { for (var k = 0; k < c.force.length / 3; k++) contactMax = Math.max(contactMax, norm(point(c.force, k))); });
  var contactsDrawn = 0; // contact arrows drawn by the last frame
  var CAP = null;
  if (opt.capacity) {
    CAP = {
      positive: decode(opt.capacity.positive), negative: decode(opt.capacity.negative),
      perSample: opt.capacity.positive.shape[0] === N && N > 1
    };
  }
  // The verdict's effort shares (%), when given: they replace the share computed here.
  var SHARE = opt.share ? decode(opt.share) : null;
  // A grasp's payload: its box and its pose at every sample.
  var GRASP = null;
  if (opt.grasp_payload) {
    var gp = opt.grasp_payload;
    GRASP = { size: gp.size, axes: gp.axes, source: gp.source, pos: decode(gp.pos), rot: decode(gp.rot) };
  }
  var t0 = time[0], t1 = time[N - 1];

  // ---------------------------------------------------------------------------------------------
  // Small 3-D algebra: vectors [x, y, z], rotations row-major arrays of 9.

  function mul(a, b) {
    var r = new Array(9);
    for (var i = 0; i < 3; i++) for (var j = 0; j < 3; j++)
      r[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
    return r;
  }
  function apply(m, v) {
    return [m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
      m[6] * v[0] + m[7] * v[1] + m[8] * v[2]];
  }
  function add(a, b) { return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]; }
  function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
  function scale(a, s) { return [a[0] * s, a[1] * s, a[2] * s]; }
  function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
  function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
  function norm(a) { return Math.sqrt(dot(a, a)); }
  function unit(a) { var n = norm(a); return n > 0 ? scale(a, 1 / n) : [0, 0, 0]; }
  /** Rotation by `angle` about the unit `axis` (Rodrigues). */
  function axisAngle(axis, angle) {
    var c = Math.cos(angle), s = Math.sin(angle), t = 1 - c, x = axis[0], y = axis[1], z = axis[2];
    return [t * x * x + c, t * x * y - s * z, t * x * z + s * y,
      t * x * y + s * z, t * y * y + c, t * y * z - s * x,
      t * x * z - s * y, t * y * z + s * x, t * z * z + c];
  }
  var IDENTITY = [1, 0, 0, 0, 1, 0, 0, 0, 1];

  // ---------------------------------------------------------------------------------------------
  // Kinematics of one sample: body poses from the joint values, as evasolve computes them.

  /** World poses of every body, every frame and every centre of mass at sample k. */
  function pose(k) {
    var rot = new Array(nb), pos = new Array(nb), com = new Array(nb);
    for (var i = 0; i < nb; i++) {
      var b = model.bodies[i];
      var pr = b.parent === null ? IDENTITY : rot[b.parent];
      var pp = b.parent === null ? [0, 0, 0] : pos[b.parent];
      var frame = mul(pr, b.origin.rot);
      var r = apply(pr, b.origin.pos);
      var value = b.scale * Q[k * nv + b.dof] + b.offset;
      if (b.kind === 'prismatic') {
        rot[i] = frame;
        pos[i] = add(pp, add(r, scale(apply(frame, b.axis), value)));
      } else {
        rot[i] = mul(frame, axisAngle(b.axis, value));
        pos[i] = add(pp, r);
      }
      com[i] = add(pos[i], apply(rot[i], b.com));
    }
    var frames = model.frames.map(function (f) {
      if (f.body === null) return { rot: f.offset.rot, pos: f.offset.pos };
      return { rot: mul(rot[f.body], f.offset.rot), pos: add(pos[f.body], apply(rot[f.body], f.offset.pos)) };
    });
    return { rot: rot, pos: pos, com: com, frames: frames };
  }

  function point(arr, k) { return [arr[3 * k], arr[3 * k + 1], arr[3 * k + 2]]; }

  /** The base: the root link's frame (a frame with no body and no offset), else the origin. */
  var basePos = [0, 0, 0];
  model.frames.forEach(function (f) {
    if (f.body === null && norm(f.offset.pos) === 0) basePos = f.offset.pos;
  });

  /** The 8 corners of box b at the given frame poses. */
  function boxCorners(b, frames) {
    var f = frames[b.frame];
    var rot = mul(f.rot, b.pose.rot);
    var c = add(f.pos, apply(f.rot, b.pose.pos));
    var out = [];
    for (var i = 0; i < 8; i++) {
      var local = [(i & 1 ? 0.5 : -0.5) * b.size[0], (i & 2 ? 0.5 : -0.5) * b.size[1], (i & 4 ? 0.5 : -0.5) * b.size[2]];
      out.push(add(c, apply(rot, local)));
    }
    return out;
  }
  var grasped = false; // the grasped payload's box has been drawn
  /** The 8 corners of the grasped payload's box at sample k, in the order of boxCorners. */
  function graspCorners(k) {
    var r = Array.prototype.slice.call(GRASP.rot, 9 * k, 9 * k + 9);
    return boxCorners({ frame: 0, size: GRASP.size, pose: { rot: GRASP.axes, pos: [0, 0, 0] } },
      [{ rot: r, pos: point(GRASP.pos, k) }]);
  }
  /** The links' shapes (boxes and capsules), each fixed in a frame; none in an older block. */
  var SHAPES = D.shapes || [];
  /** Shape sh at the given frame poses: its centre, axes and, for a capsule, its two cap centres. */
  function shapeAt(sh, frames) {
    var f = frames[sh.frame];
    var rot = mul(f.rot, sh.pose.rot);
    var c = add(f.pos, apply(f.rot, sh.pose.pos));
    var zAxis = [rot[2], rot[5], rot[8]];
    var half = scale(zAxis, 0.5 * sh.length);
    return { centre: c, rot: rot, a: sub(c, half), b: add(c, half) };
  }
  /** The points that bound shape sh at the given frame poses (corners, or the caps' extremes). */
  function shapePoints(sh, frames) {
    if (sh.kind === 'box') return boxCorners(sh, frames);
    var at = shapeAt(sh, frames), r = sh.radius, out = [];
    [at.a, at.b].forEach(function (p) {
      for (var i = 0; i < 3; i++) {
        var e = [0, 0, 0]; e[i] = r;
        out.push(add(p, e), sub(p, e));
      }
    });
    return out;
  }
  var shapesDrawn = 0; // shapes drawn by the last frame
  var BOX_EDGES = [[0, 1], [2, 3], [4, 5], [6, 7], [0, 2], [1, 3], [4, 6], [5, 7], [0, 4], [1, 5], [2, 6], [3, 7]];

  // Check the page's kinematics against the solved end-effector trace at every sample: the
  // largest distance goes into the status block (a wrong pose code or a corrupt block shows).
  var fkError = 0;
  for (var k = 0; k < N; k++) {
    var p = pose(k).frames[model.end_effector].pos;
    fkError = Math.max(fkError, norm(sub(p, point(EE, k))));
  }

  // ---------------------------------------------------------------------------------------------
  // Effort shares and colours.

  /**
   * The effort as a share of the capacity of the side used: the verdict's 100 - margin (%)
   * when the block has it; else |effort| over the capacity (or the URDF effort limit). Null
   * when there is none.
   */
  function share(k, j) {
    if (SHARE) {
      var v = SHARE[k * nv + j];
      return isFinite(v) ? v / 100 : null;
    }
    var effort = EFFORT[k * nv + j];
    if (CAP) {
      var row = CAP.perSample ? k : 0;
      var cap = effort >= 0 ? CAP.positive[row * nv + j] : CAP.negative[row * nv + j];
      return cap > 0 ? Math.abs(effort) / cap : null;
    }
    var e = model.dofs[j].effort;
    return e ? Math.abs(effort) / e : null;
  }
  function shareColour(s) {
    if (s === null || !isFinite(s)) return '#b0b0b0';
    if (s > 1) return '#7a0a6e';
    var hue = 120 * (1 - s);
    var light = 42 + 8 * Math.sin(Math.PI * s);
    return 'hsl(' + hue.toFixed(1) + ',78%,' + light.toFixed(1) + '%)';
  }
  var PALETTE = ['#1f77b4', '#ff7f0e', '#2ca02c', '#d62728', '#9467bd', '#8c564b', '#e377c2', '#7f7f7f', '#bcbd22', '#17becf'];
  function jointColour(j) { return PALETTE[j % PALETTE.length]; }

  // ---------------------------------------------------------------------------------------------
  // The view: planar (every joint axis parallel) or orbit.

  var V = D.view;
  var planar = V.planar;
  var cam = { yaw: -0.95, pitch: 0.38, zoom: 1, panX: 0, panY: 0 };
  var U = unit(V.world_up);
  // Horizontal basis for the orbit camera.
  var A = unit(cross(Math.abs(U[2]) < 0.9 ? [0, 0, 1] : [0, 1, 0], U));
  if (Math.abs(U[2]) > 0.9) A = [1, 0, 0];
  var B = cross(U, A);

  /** Screen basis (right, up) and depth direction of the current view. */
  function basis() {
    if (planar) return { right: V.right, up: V.up, eye: V.normal };
    var cp = Math.cos(cam.pitch), sp = Math.sin(cam.pitch);
    var eye = add(scale(add(scale(A, Math.cos(cam.yaw)), scale(B, Math.sin(cam.yaw))), cp), scale(U, sp));
    var right = unit(cross(U, eye));
    return { right: right, up: cross(eye, right), eye: eye };
  }

  // Everything that may be drawn, for the scene's extent: joint origins, frames and box corners
  // at up to 400 samples, and both paths.
  var scenePoints = [];
  (function () {
    var step = Math.max(1, Math.floor(N / 400));
    for (var k = 0; k < N; k += step) collect(k);
    collect(N - 1);
    function collect(k) {
      var P = pose(k);
      P.pos.forEach(function (p) { scenePoints.push(p); });
      P.frames.forEach(function (f) { scenePoints.push(f.pos); });
      D.boxes.forEach(function (b) { boxCorners(b, P.frames).forEach(function (c) { scenePoints.push(c); }); });
      SHAPES.forEach(function (sh) { shapePoints(sh, P.frames).forEach(function (c) { scenePoints.push(c); }); });
      if (GRASP) graspCorners(k).forEach(function (c) { scenePoints.push(c); });
      scenePoints.push(point(TARGET, k), point(EE, k));
    }
    scenePoints.push(basePos);
  })();
  var centre = [0, 0, 0], radius = 0;
  (function () {
    var lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    scenePoints.forEach(function (p) { for (var i = 0; i < 3; i++) { lo[i] = Math.min(lo[i], p[i]); hi[i] = Math.max(hi[i], p[i]); } });
    centre = scale(add(lo, hi), 0.5);
    scenePoints.forEach(function (p) { radius = Math.max(radius, norm(sub(p, centre))); });
    if (!(radius > 0)) radius = 1;
  })();
  var groundLevel = Math.min.apply(null, scenePoints.map(function (p) { return dot(p, U); }));

  // ---------------------------------------------------------------------------------------------
  // Canvases.

  var view = document.getElementById('view');
  var effortsCanvas = document.getElementById('efforts');
  var anglesCanvas = document.getElementById('angles');
  var slider = document.getElementById('slider');
  var playButton = document.getElementById('play');
  var speedSelect = document.getElementById('speed');
  var clock = document.getElementById('clock');

  /** Sizes a canvas to its box at the screen's pixel ratio; returns its 2-D context in CSS px. */
  function fit(canvas, cssHeight) {
    var dpr = window.devicePixelRatio || 1;
    var w = canvas.clientWidth || 300;
    var h = cssHeight || canvas.clientHeight || 150;
    if (cssHeight) canvas.style.height = cssHeight + 'px';
    canvas.width = Math.round(w * dpr);
    canvas.height = Math.round(h * dpr);
    var ctx = canvas.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    return { ctx: ctx, w: w, h: h };
  }

  /** A round step for a grid spanning `span` with about `count` lines. */
  function niceStep(span, count) {
    var raw = span / count, p = Math.pow(10, Math.floor(Math.log10(raw)));
    var m = raw / p;
    return (m < 1.5 ? 1 : m < 3.5 ? 2 : m < 7.5 ? 5 : 10) * p;
  }
  function fmt(v, digits) {
    if (!isFinite(v)) return '-';
    var a = Math.abs(v);
    if (a !== 0 && (a < 1e-3 || a >= 1e5)) return v.toExponential(2);
    return v.toFixed(digits);
  }
  // A share in %, with the decimals it takes to show which side of 100 it is on (100.04).
  function pct(v) {
    for (var d = 0; d < 6; d++) {
      var t = v.toFixed(d);
      if (v === 100 || Number(t) !== 100) return t;
    }
    return v.toFixed(6);
  }
  function axisName(v) {
    var names = ['x', 'y', 'z'];
    for (var i = 0; i < 3; i++) if (Math.abs(Math.abs(v[i]) - 1) < 1e-9) return (v[i] < 0 ? '-' : '') + names[i];
    return '(' + v.map(function (c) { return c.toFixed(2); }).join(', ') + ')';
  }

  // ---------------------------------------------------------------------------------------------
  // Drawing the motion.

  var current = 0; // sample index
  var stride = Math.max(1, Math.ceil(N / 4000)); // paths drawn with at most about 4000 points

  function drawView() {
    var c = fit(view);
    var ctx = c.ctx, w = c.w, h = c.h;
    ctx.clearRect(0, 0, w, h);
    var bs = basis();
    var s = 0.9 * Math.min(w, h) / (2 * radius) * cam.zoom;
    var cx = w / 2 + cam.panX, cy = h / 2 + cam.panY;
    var c0 = [dot(centre, bs.right), dot(centre, bs.up)];
    function px(p) { return [cx + s * (dot(p, bs.right) - c0[0]), cy - s * (dot(p, bs.up) - c0[1])]; }
    function line(a, b) { var p = px(a), q = px(b); ctx.moveTo(p[0], p[1]); ctx.lineTo(q[0], q[1]); }
    function path(arr, upTo) {
      ctx.beginPath();
      var first = true;
      for (var k = 0; k <= upTo; k += stride) {
        var p = px(point(arr, k));
        if (first) { ctx.moveTo(p[0], p[1]); first = false; } else ctx.lineTo(p[0], p[1]);
      }
      var e = px(point(arr, upTo));
      if (first) ctx.moveTo(e[0], e[1]); else ctx.lineTo(e[0], e[1]);
      ctx.stroke();
    }

    var g = { ctx: ctx, w: w, h: h, px: px, line: line, path: path };
    drawGround(g);
    drawPaths(g);
    var P = pose(current);
    drawShapes(g, P, bs);
    drawBoxes(g, P);
    drawFigure(g, P);
    drawBaseForce(g);
    drawContactForces(g, P);
    drawJoints(g, P);
  }

  /** The ground grid (in the plane of a planar task) and the world axes. */
  function drawGround(g, P) {
    var ctx = g.ctx, px = g.px, line = g.line, path = g.path, w = g.w, h = g.h;
    // Ground grid and axes.
    var step = niceStep(2 * radius, 10);
    ctx.lineWidth = 1;
    ctx.strokeStyle = '#e4e4e4';
    ctx.beginPath();
    var g1, g2, origin;
    if (planar) {
      g1 = V.right; g2 = V.up; origin = scale(V.normal, dot(centre, V.normal));
    } else {
      g1 = A; g2 = B; origin = scale(U, groundLevel);
    }
    var a0 = Math.floor((dot(centre, g1) - 1.2 * radius) / step), a1 = Math.ceil((dot(centre, g1) + 1.2 * radius) / step);
    var b0 = Math.floor((dot(centre, g2) - 1.2 * radius) / step), b1 = Math.ceil((dot(centre, g2) + 1.2 * radius) / step);
    for (var i = a0; i <= a1; i++) line(add(origin, add(scale(g1, i * step), scale(g2, b0 * step))), add(origin, add(scale(g1, i * step), scale(g2, b1 * step))));
    for (var j = b0; j <= b1; j++) line(add(origin, add(scale(g1, a0 * step), scale(g2, j * step))), add(origin, add(scale(g1, a1 * step), scale(g2, j * step))));
    ctx.stroke();
    var axisLength = 0.25 * radius;
    var axes = planar ? [[V.right, '#c62828'], [V.up, '#2e7d32']] : [[[1, 0, 0], '#c62828'], [[0, 1, 0], '#2e7d32'], [[0, 0, 1], '#1565c0']];
    ctx.font = '12px sans-serif';
    axes.forEach(function (a) {
      var o = planar ? origin : [0, 0, 0];
      var tip = add(o, scale(a[0], axisLength));
      ctx.strokeStyle = a[1]; ctx.fillStyle = a[1]; ctx.lineWidth = 2;
      ctx.beginPath(); line(o, tip); ctx.stroke();
      var p = px(tip);
      ctx.fillText(axisName(a[0]), p[0] + 3, p[1] - 3);
    });
    ctx.fillStyle = '#777';
    ctx.fillText('grid ' + fmt(step, step < 0.1 ? 3 : 2) + ' m', 10, h - 10);
  }

  /** Paths: the commanded one whole, the traced and the replayed ones up to now. */
  function drawPaths(g, P) {
    var ctx = g.ctx, px = g.px, line = g.line, path = g.path, w = g.w, h = g.h;
    // Paths: commanded (whole), traced and replayed (up to now).
    ctx.lineCap = 'round'; ctx.lineJoin = 'round';
    ctx.strokeStyle = 'rgba(235,120,120,0.55)'; ctx.lineWidth = 6;
    path(TARGET, N - 1);
    if (REPLAYED) {
      ctx.strokeStyle = '#cc5500'; ctx.lineWidth = 1.5; ctx.setLineDash([5, 4]);
      path(REPLAYED, current);
      ctx.setLineDash([]);
    }
    ctx.strokeStyle = '#1946aa'; ctx.lineWidth = 2;
    path(EE, current);
  }

  /**
   * The links' shapes, farthest first: a box as its projected outline, filled, and its edges; a
   * capsule as a stroke of its diameter with round ends (in this parallel projection its exact
   * outline), a sphere as a disc.
   */
  function drawShapes(g, P, bs) {
    var ctx = g.ctx, px = g.px;
    var s = Math.abs(px([0, 0, 0])[0] - px(bs.right)[0]); // pixels per metre
    var placed = SHAPES.map(function (sh) {
      var at = shapeAt(sh, P.frames);
      return { sh: sh, at: at, depth: dot(at.centre, bs.eye) };
    });
    placed.sort(function (a, b) { return a.depth - b.depth; });
    ctx.save();
    ctx.lineCap = 'round'; ctx.lineJoin = 'round';
    placed.forEach(function (q) {
      var sh = q.sh;
      if (sh.kind === 'box') {
        var corners = boxCorners(sh, P.frames).map(px);
        var hull = convexHull(corners);
        ctx.fillStyle = 'rgba(150,170,205,0.55)';
        ctx.beginPath();
        hull.forEach(function (p, i) { if (i) ctx.lineTo(p[0], p[1]); else ctx.moveTo(p[0], p[1]); });
        ctx.closePath(); ctx.fill();
        ctx.strokeStyle = 'rgba(70,85,115,0.6)'; ctx.lineWidth = 0.8;
        ctx.beginPath();
        BOX_EDGES.forEach(function (e) { ctx.moveTo(corners[e[0]][0], corners[e[0]][1]); ctx.lineTo(corners[e[1]][0], corners[e[1]][1]); });
        ctx.stroke();
      } else {
        var a = px(q.at.a), b = px(q.at.b), w = Math.max(1, 2 * sh.radius * s);
        ctx.fillStyle = ctx.strokeStyle = 'rgba(150,170,205,0.55)';
        if (Math.hypot(b[0] - a[0], b[1] - a[1]) < 0.5) {
          ctx.beginPath(); ctx.arc(a[0], a[1], w / 2, 0, 2 * Math.PI); ctx.fill();
        } else {
          ctx.lineWidth = w;
          ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0], b[1]); ctx.stroke();
        }
      }
    });
    ctx.restore();
    shapesDrawn = placed.length;
  }

  /** Payload boxes: the outline of the projected corners, filled, then the edges. */
  function drawBoxes(g, P) {
    var ctx = g.ctx, px = g.px, line = g.line, path = g.path, w = g.w, h = g.h;
    // Payload boxes: the outline of the projected corners, filled, then the edges.
    var all = D.boxes.map(function (b) { return boxCorners(b, P.frames); });
    if (GRASP) { all.push(graspCorners(current)); grasped = true; }
    all.forEach(function (world) {
      var corners = world.map(px);
      var hull = convexHull(corners);
      ctx.fillStyle = 'rgba(120,120,135,0.16)';
      ctx.beginPath();
      hull.forEach(function (p, i) { if (i) ctx.lineTo(p[0], p[1]); else ctx.moveTo(p[0], p[1]); });
      ctx.closePath(); ctx.fill();
      ctx.strokeStyle = '#666a78'; ctx.lineWidth = 1.2;
      ctx.beginPath();
      BOX_EDGES.forEach(function (e) { ctx.moveTo(corners[e[0]][0], corners[e[0]][1]); ctx.lineTo(corners[e[1]][0], corners[e[1]][1]); });
      ctx.stroke();
    });
  }

  /** Links between joint origins, to the frames fixed in each body, and the base. */
  function drawFigure(g, P) {
    var ctx = g.ctx, px = g.px, line = g.line, path = g.path, w = g.w, h = g.h;
    // Links between joint origins, and from each body to the frames fixed in it.
    ctx.strokeStyle = '#2b2b2b'; ctx.lineWidth = 4;
    ctx.beginPath();
    model.bodies.forEach(function (b, i) { line(b.parent === null ? basePos : P.pos[b.parent], P.pos[i]); });
    ctx.stroke();
    ctx.strokeStyle = '#777'; ctx.lineWidth = 2;
    ctx.beginPath();
    model.frames.forEach(function (f, i) {
      if (f.body !== null && norm(f.offset.pos) > 1e-9) line(P.pos[f.body], P.frames[i].pos);
    });
    ctx.stroke();

    // The base: a hatched block under the root.
    var bp = px(basePos);
    ctx.fillStyle = '#444';
    ctx.beginPath(); ctx.moveTo(bp[0], bp[1]); ctx.lineTo(bp[0] - 9, bp[1] + 13); ctx.lineTo(bp[0] + 9, bp[1] + 13); ctx.closePath(); ctx.fill();
    ctx.strokeStyle = '#444'; ctx.lineWidth = 1;
    ctx.beginPath();
    for (var hI = -12; hI <= 8; hI += 5) { ctx.moveTo(bp[0] + hI, bp[1] + 19); ctx.lineTo(bp[0] + hI + 5, bp[1] + 14); }
    ctx.moveTo(bp[0] - 13, bp[1] + 14); ctx.lineTo(bp[0] + 13, bp[1] + 14);
    ctx.stroke();
  }

  /** The base reaction force as an arrow, when the data has one. */
  function drawBaseForce(g, P) {
    var ctx = g.ctx, px = g.px, line = g.line, path = g.path, w = g.w, h = g.h;
    // Base reaction force, when given.
    if (BASE_FORCE) {
      var F = point(BASE_FORCE, Math.min(current, BASE_FORCE.length / 3 - 1));
      var fmax = 0;
      for (var q = 0; q < BASE_FORCE.length / 3; q++) fmax = Math.max(fmax, norm(point(BASE_FORCE, q)));
      if (fmax > 0) {
        var tip = add(basePos, scale(F, 0.6 * radius / fmax));
        arrow(ctx, px(basePos), px(tip), '#0a7f6f');
        var tp = px(tip);
        ctx.fillStyle = '#0a7f6f'; ctx.font = '12px sans-serif';
        ctx.fillText('base force ' + fmt(norm(F), 1) + ' N', tp[0] + 5, tp[1] - 9);
      }
    }
  }

  /** Each contact's force as an arrow at its link (the world's force on it), when the data has contacts. */
  function drawContactForces(g, P) {
    var ctx = g.ctx, px = g.px;
    contactsDrawn = 0;
    if (!(contactMax > 0)) return;
    CONTACTS.forEach(function (c) {
      var F = point(c.force, Math.min(current, c.force.length / 3 - 1));
      var at = P.frames[c.frame].pos;
      var tip = add(at, scale(F, 0.6 * radius / contactMax));
      arrow(ctx, px(at), px(tip), '#c05a00');
      var tp = px(tip);
      ctx.fillStyle = '#c05a00'; ctx.font = '12px sans-serif';
      ctx.fillText(c.link + ' ' + fmt(norm(F), 1) + ' N', tp[0] + 5, tp[1] + 14);
      contactsDrawn++;
    });
  }

  /** Joints coloured by effort share, centres of mass, the end-effector. */
  function drawJoints(g, P) {
    var ctx = g.ctx, px = g.px, line = g.line, path = g.path, w = g.w, h = g.h;
    // Joints coloured by effort share, centres of mass, end-effector.
    model.bodies.forEach(function (b, i) {
      var p = px(P.pos[i]);
      var sh = share(current, b.dof);
      ctx.fillStyle = shareColour(sh);
      ctx.strokeStyle = '#111'; ctx.lineWidth = sh !== null && sh > 1 ? 3 : 1.3;
      ctx.beginPath(); ctx.arc(p[0], p[1], 7, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
    });
    model.bodies.forEach(function (b, i) { if (b.mass > 0) comSymbol(ctx, px(P.com[i]), 5); });
    var ee = px(P.frames[model.end_effector].pos);
    ctx.strokeStyle = '#c81e1e'; ctx.lineWidth = 2;
    ctx.beginPath(); ctx.moveTo(ee[0] - 6, ee[1]); ctx.lineTo(ee[0] + 6, ee[1]); ctx.moveTo(ee[0], ee[1] - 6); ctx.lineTo(ee[0], ee[1] + 6); ctx.stroke();
  }


  function arrow(ctx, a, b, colour) {
    var dx = b[0] - a[0], dy = b[1] - a[1], l = Math.hypot(dx, dy);
    if (l < 1) return;
    var ux = dx / l, uy = dy / l;
    ctx.strokeStyle = colour; ctx.fillStyle = colour; ctx.lineWidth = 2.5;
    ctx.beginPath(); ctx.moveTo(a[0], a[1]); ctx.lineTo(b[0] - 8 * ux, b[1] - 8 * uy); ctx.stroke();
    ctx.beginPath(); ctx.moveTo(b[0], b[1]);
    ctx.lineTo(b[0] - 11 * ux - 5 * uy, b[1] - 11 * uy + 5 * ux); ctx.lineTo(b[0] - 11 * ux + 5 * uy, b[1] - 11 * uy - 5 * ux);
    ctx.closePath(); ctx.fill();
  }

  /** The centre-of-mass symbol: a circle with two opposite black quarters. */
  function comSymbol(ctx, p, r) {
    ctx.fillStyle = '#fff'; ctx.strokeStyle = '#111'; ctx.lineWidth = 1;
    ctx.beginPath(); ctx.arc(p[0], p[1], r, 0, 2 * Math.PI); ctx.fill(); ctx.stroke();
    ctx.fillStyle = '#111';
    [0, Math.PI].forEach(function (a) {
      ctx.beginPath(); ctx.moveTo(p[0], p[1]); ctx.arc(p[0], p[1], r, a, a + Math.PI / 2); ctx.closePath(); ctx.fill();
    });
  }

  /** Convex hull of 2-D points (monotone chain), counter-clockwise. */
  function convexHull(points) {
    var p = points.slice().sort(function (a, b) { return a[0] - b[0] || a[1] - b[1]; });
    if (p.length < 3) return p;
    function turn(o, a, b) { return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]); }
    var lower = [], upper = [];
    p.forEach(function (q) { while (lower.length >= 2 && turn(lower[lower.length - 2], lower[lower.length - 1], q) <= 0) lower.pop(); lower.push(q); });
    for (var i = p.length - 1; i >= 0; i--) {
      var q = p[i];
      while (upper.length >= 2 && turn(upper[upper.length - 2], upper[upper.length - 1], q) <= 0) upper.pop();
      upper.push(q);
    }
    return lower.slice(0, -1).concat(upper.slice(0, -1));
  }

  // ---------------------------------------------------------------------------------------------
  // Side panel: effort curves with a time cursor; joint angles against their limits.

  var effortPlot = null; // cached background: {image, x(t), w, h}

  function effortRange() {
    var lo = Infinity, hi = -Infinity;
    for (var i = 0; i < EFFORT.length; i++) { lo = Math.min(lo, EFFORT[i]); hi = Math.max(hi, EFFORT[i]); }
    if (!(hi > lo)) { lo -= 1; hi += 1; }
    var pad = 0.06 * (hi - lo);
    return [lo - pad, hi + pad];
  }
  var tauRange = effortRange();

  /** Draws the effort curves once per size: per pixel column the lowest and highest value. */
  function drawEffortBackground() {
    var c = fit(effortsCanvas, 210);
    var ctx = c.ctx, w = c.w, h = c.h;
    var left = 52, right = 8, top = 6, bottom = 22;
    var pw = w - left - right, ph = h - top - bottom;
    function X(t) { return left + pw * (t1 > t0 ? (t - t0) / (t1 - t0) : 0); }
    function Y(v) { return top + ph * (1 - (v - tauRange[0]) / (tauRange[1] - tauRange[0])); }
    ctx.clearRect(0, 0, w, h);
    ctx.font = '11px sans-serif'; ctx.fillStyle = '#555'; ctx.strokeStyle = '#ececec'; ctx.lineWidth = 1;
    var ys = niceStep(tauRange[1] - tauRange[0], 5);
    ctx.beginPath();
    for (var v = Math.ceil(tauRange[0] / ys) * ys; v <= tauRange[1]; v += ys) {
      ctx.moveTo(left, Y(v)); ctx.lineTo(left + pw, Y(v));
      ctx.fillText(fmt(v, ys < 1 ? 2 : 0), 2, Y(v) + 4);
    }
    var ts = niceStep(t1 - t0 || 1, 6);
    for (var t = Math.ceil(t0 / ts) * ts; t <= t1 + 1e-9; t += ts) {
      ctx.moveTo(X(t), top); ctx.lineTo(X(t), top + ph);
      ctx.fillText(fmt(t, ts < 1 ? 2 : 0), X(t) - 6, h - 6);
    }
    ctx.stroke();
    ctx.fillText('t (s)', 2, h - 6);
    ctx.strokeStyle = '#999'; ctx.strokeRect(left, top, pw, ph);
    var columns = Math.max(1, Math.round(pw));
    for (var j = 0; j < nv; j++) {
      ctx.strokeStyle = jointColour(j); ctx.lineWidth = 1.4;
      ctx.beginPath();
      if (N <= 2 * columns) {
        for (var k = 0; k < N; k++) { var y = Y(EFFORT[k * nv + j]); if (k) ctx.lineTo(X(time[k]), y); else ctx.moveTo(X(time[k]), y); }
      } else {
        var per = N / columns;
        for (var col = 0; col < columns; col++) {
          var a = Math.floor(col * per), b = Math.min(N, Math.floor((col + 1) * per));
          var lo = Infinity, hi = -Infinity, first = EFFORT[a * nv + j], last = EFFORT[(b - 1) * nv + j];
          for (var kk = a; kk < b; kk++) { var val = EFFORT[kk * nv + j]; if (val < lo) lo = val; if (val > hi) hi = val; }
          var x = X(time[a]);
          if (col) ctx.lineTo(x, Y(first)); else ctx.moveTo(x, Y(first));
          ctx.lineTo(x, Y(lo)); ctx.lineTo(x, Y(hi)); ctx.lineTo(x, Y(last));
        }
      }
      ctx.stroke();
    }
    effortPlot = { image: ctx.getImageData(0, 0, effortsCanvas.width, effortsCanvas.height), X: X, ctx: ctx, top: top, ph: ph };
  }

  function drawEffortCursor() {
    if (!effortPlot) drawEffortBackground();
    var ctx = effortPlot.ctx;
    ctx.putImageData(effortPlot.image, 0, 0);
    var x = effortPlot.X(time[current]);
    ctx.strokeStyle = '#111'; ctx.lineWidth = 1;
    ctx.beginPath(); ctx.moveTo(x, effortPlot.top); ctx.lineTo(x, effortPlot.top + effortPlot.ph); ctx.stroke();
  }

  var tableCells = [];
  (function buildEffortTable() {
    var table = document.getElementById('effort-table');
    var head = table.insertRow();
    ['joint', 'effort', CAP ? 'capacity' : 'limit', 'share'].forEach(function (t, i) {
      var cell = head.insertCell(); cell.textContent = t; if (i) cell.className = 'num'; cell.style.color = '#666';
    });
    model.dofs.forEach(function (d, j) {
      var row = table.insertRow();
      var name = row.insertCell();
      var key = document.createElement('span'); key.className = 'key'; key.style.borderColor = jointColour(j);
      name.appendChild(key); name.appendChild(document.createTextNode(' ' + d.name));
      var cells = [row.insertCell(), row.insertCell(), row.insertCell()];
      cells.forEach(function (c) { c.className = 'num'; });
      tableCells.push(cells);
    });
  })();

  function updateEffortTable() {
    model.dofs.forEach(function (d, j) {
      var unitName = d.kind === 'prismatic' ? ' N' : ' N m';
      var effort = EFFORT[current * nv + j];
      var cells = tableCells[j];
      cells[0].textContent = fmt(effort, 2) + unitName;
      var limit;
      var s = share(current, j);
      if (CAP) {
        // The capacity of the side the effort uses, at this angle; none judged: no limit.
        var row = CAP.perSample ? current : 0;
        if (s === null) limit = 'no limit';
        else limit = effort >= 0 ? '+' + fmt(CAP.positive[row * nv + j], 1) : '-' + fmt(CAP.negative[row * nv + j], 1);
      } else limit = d.effort ? fmt(d.effort, 1) : 'no limit';
      cells[1].textContent = limit;
      cells[2].textContent = s === null ? '-' : pct(100 * s) + ' %';
      cells[2].style.color = s !== null && s > 1 ? '#7a0a6e' : '';
      cells[2].style.fontWeight = s !== null && s > 1 ? 'bold' : '';
    });
  }

  // Joint ranges over the run, for the angle bars.
  var qMin = new Array(nv).fill(Infinity), qMax = new Array(nv).fill(-Infinity);
  for (var kq = 0; kq < N; kq++) for (var jq = 0; jq < nv; jq++) {
    var vq = Q[kq * nv + jq]; qMin[jq] = Math.min(qMin[jq], vq); qMax[jq] = Math.max(qMax[jq], vq);
  }

  function drawAngles() {
    var rowH = 30;
    var c = fit(anglesCanvas, 14 + rowH * nv);
    var ctx = c.ctx, w = c.w;
    ctx.clearRect(0, 0, w, c.h);
    var left = 130, right = 66, bw = w - left - right;
    model.dofs.forEach(function (d, j) {
      var rot = d.kind !== 'prismatic';
      var conv = rot ? 180 / Math.PI : 1000, unitName = rot ? '°' : ' mm';
      var lower = d.lower === null ? -Infinity : d.lower, upper = d.upper === null ? Infinity : d.upper;
      var lo = Math.min(qMin[j], isFinite(lower) ? lower : qMin[j]);
      var hi = Math.max(qMax[j], isFinite(upper) ? upper : qMax[j]);
      var span = hi - lo || (rot ? 0.2 : 0.02);
      lo -= 0.08 * span; hi += 0.08 * span;
      function X(v) { return left + bw * (v - lo) / (hi - lo); }
      var y = 8 + rowH * j;
      ctx.font = '12px sans-serif'; ctx.fillStyle = '#222';
      var label = d.name;
      while (label.length > 3 && ctx.measureText(label).width > left - 8) label = label.slice(0, -2) + '…';
      ctx.fillText(label, 4, y + 13);
      // Outside the limits: hatched grey.
      ctx.fillStyle = '#f1f1f1'; ctx.fillRect(left, y + 2, bw, 14);
      ctx.fillStyle = '#d9d9d9';
      if (isFinite(lower)) ctx.fillRect(left, y + 2, X(lower) - left, 14);
      if (isFinite(upper)) ctx.fillRect(X(upper), y + 2, left + bw - X(upper), 14);
      // The range the run sweeps.
      ctx.fillStyle = 'rgba(31,119,180,0.28)';
      ctx.fillRect(X(qMin[j]), y + 4, Math.max(1, X(qMax[j]) - X(qMin[j])), 10);
      ctx.strokeStyle = '#555'; ctx.lineWidth = 1;
      ctx.beginPath();
      if (isFinite(lower)) { ctx.moveTo(X(lower), y); ctx.lineTo(X(lower), y + 18); }
      if (isFinite(upper)) { ctx.moveTo(X(upper), y); ctx.lineTo(X(upper), y + 18); }
      ctx.stroke();
      var v = Q[current * nv + j];
      var outside = v < lower - 1e-9 || v > upper + 1e-9;
      ctx.strokeStyle = outside ? '#c00' : jointColour(j); ctx.lineWidth = 3;
      ctx.beginPath(); ctx.moveTo(X(v), y); ctx.lineTo(X(v), y + 18); ctx.stroke();
      ctx.font = '10px sans-serif'; ctx.fillStyle = '#777';
      if (isFinite(lower)) ctx.fillText((lower * conv).toFixed(0), X(lower) - 8, y + 27);
      if (isFinite(upper)) ctx.fillText((upper * conv).toFixed(0), X(upper) - 8, y + 27);
      ctx.font = '12px sans-serif'; ctx.fillStyle = outside ? '#c00' : '#222';
      ctx.fillText((v * conv).toFixed(1) + unitName, left + bw + 6, y + 13);
    });
  }

  // ---------------------------------------------------------------------------------------------
  // Legend and titles.

  (function legend() {
    document.getElementById('title').textContent = D.task.name;
    if (opt.verdict) {
      // The verdict as the table's first line says it: FEASIBLE, NOT FEASIBLE or UNDETERMINED.
      var verdict = document.createElement('div');
      verdict.id = 'verdict';
      verdict.className = 'verdict ' + opt.verdict.status;
      verdict.textContent = opt.verdict.headline;
      document.getElementById('title').parentNode.appendChild(verdict);
    }
    var g = D.task.gravity;
    document.getElementById('subtitle').textContent = D.task.robot + ' · end-effector ' + D.task.end_effector + ' · ' +
      N + ' samples over ' + fmt(D.task.duration, 2) + ' s · gravity ' + (norm(g) > 0 ? '(' + g.join(', ') + ') m/s²' : 'none') +
      ' · ' + (planar ? 'planar view (' + axisName(V.right) + ' right, ' + axisName(V.up) + ' up)' :
        'orbit view (' + axisName(U) + ' up, from ' + (V.up_source || 'gravity') + ')');
    var el = document.getElementById('view-legend');
    var rows = [
      '<div class="row"><span class="swatch" style="border-color:rgba(235,120,120,0.7);border-top-width:6px"></span>commanded path</div>',
      '<div class="row"><span class="swatch" style="border-color:#1946aa"></span>traced path (' + D.task.end_effector + ')</div>'
    ];
    if (REPLAYED) rows.push('<div class="row"><span class="swatch" style="border-color:#cc5500;border-top-style:dashed"></span>dynamic replay</div>');
    if (GRASP) rows.push('<div class="row"><span class="swatch" style="border-color:#666a78;border-top-width:8px;opacity:0.5"></span>grasped payload (' +
      GRASP.size.map(function (s) { return s.toFixed(2); }).join(' × ') + ' m, ' + GRASP.source + ')</div>');
    if (D.boxes.length) rows.push('<div class="row"><span class="swatch" style="border-color:#666a78;border-top-width:8px;opacity:0.5"></span>payload box (' +
      D.boxes.map(function (b) { return b.size.map(function (s) { return s.toFixed(2); }).join(' × ') + ' m, ' + b.source; }).join('; ') + ')</div>');
    if (SHAPES.length) {
      var sources = [];
      SHAPES.forEach(function (sh) { if (sources.indexOf(sh.source) < 0) sources.push(sh.source); });
      rows.push('<div class="row"><span class="swatch" style="border-color:rgba(150,170,205,0.8);border-top-width:8px"></span>link shapes (' +
        SHAPES.length + ', ' + sources.join(', ') + ')</div>');
    }
    if (BASE_FORCE) rows.push('<div class="row"><span class="swatch" style="border-color:#0a7f6f"></span>base reaction force</div>');
    if (CONTACTS.length) rows.push('<div class="row"><span class="swatch" style="border-color:#c05a00"></span>contact force (world on ' +
      CONTACTS.map(function (c) { return c.link; }).join(', ') + ')</div>');
    rows.push('<div class="row"><span class="dot" style="background:#fff;background:conic-gradient(#111 0 25%,#fff 0 50%,#111 0 75%,#fff 0)"></span>centre of mass</div>');
    rows.push('<div style="margin-top:4px">joint effort / ' + (CAP ? 'capacity' : 'effort limit') + '</div><div class="gradient"></div>' +
      '<div class="ticks"><span>0</span><span>50%</span><span>100%</span></div>' +
      '<div class="row"><span class="dot" style="background:#7a0a6e"></span>over 100%' +
      ' <span class="dot" style="background:#b0b0b0;margin-left:8px"></span>no limit</div>');
    el.innerHTML = rows.join('');
    document.getElementById('view-hint').textContent = planar ? 'drag to pan · wheel to zoom · double-click to reset' : 'drag to rotate · wheel to zoom · double-click to reset';
  })();

  // ---------------------------------------------------------------------------------------------
  // Time and controls.

  slider.max = String(N - 1);
  var playing = false, speed = 1, playTime = t0, lastFrame = null, pending = false;

  function sampleAt(t) {
    var lo = 0, hi = N - 1;
    if (t <= time[0]) return 0;
    if (t >= time[N - 1]) return N - 1;
    while (hi - lo > 1) { var mid = (lo + hi) >> 1; if (time[mid] <= t) lo = mid; else hi = mid; }
    return t - time[lo] < time[hi] - t ? lo : hi;
  }

  function setSample(k) {
    current = Math.max(0, Math.min(N - 1, k));
    playTime = time[current];
    request();
  }

  var renderMs = null;
  function render() {
    var begun = performance.now();
    pending = false;
    drawView();
    drawEffortCursor();
    drawAngles();
    updateEffortTable();
    slider.value = String(current);
    clock.textContent = 't = ' + time[current].toFixed(3) + ' s / ' + fmt(t1, 2) + ' s';
    playButton.textContent = playing ? 'Pause' : 'Play';
    renderMs = Math.round(10 * (performance.now() - begun)) / 10;
    status();
  }

  function request() {
    if (!pending) { pending = true; requestAnimationFrame(frame); }
  }

  function frame(now) {
    if (playing) {
      if (lastFrame !== null) {
        playTime += (now - lastFrame) / 1000 * speed;
        if (playTime >= t1) { playTime = t1; playing = false; }
      }
      lastFrame = now;
      current = sampleAt(playTime);
    }
    render();
    if (playing) request();
  }

  function togglePlay() {
    if (!playing && current >= N - 1) { current = 0; playTime = t0; }
    playing = !playing;
    lastFrame = null;
    request();
  }

  playButton.addEventListener('click', function () { togglePlay(); playButton.blur(); });
  slider.addEventListener('input', function () { playing = false; setSample(parseInt(slider.value, 10)); });
  speedSelect.addEventListener('change', function () { speed = parseFloat(speedSelect.value); speedSelect.blur(); });

  function stepSpeed(dir) {
    var i = Math.max(0, Math.min(speedSelect.options.length - 1, speedSelect.selectedIndex + dir));
    speedSelect.selectedIndex = i;
    speed = parseFloat(speedSelect.value);
  }

  document.addEventListener('keydown', function (e) {
    if (e.target === speedSelect) return;
    var rate = D.task.rate || 1;
    switch (e.key) {
      case ' ': togglePlay(); break;
      case 'ArrowRight': playing = false; setSample(current + (e.shiftKey ? Math.round(rate) : 1)); break;
      case 'ArrowLeft': playing = false; setSample(current - (e.shiftKey ? Math.round(rate) : 1)); break;
      case 'ArrowUp': stepSpeed(1); break;
      case 'ArrowDown': stepSpeed(-1); break;
      case 'Home': playing = false; setSample(0); break;
      case 'End': playing = false; setSample(N - 1); break;
      default: return;
    }
    e.preventDefault();
  });

  // Drag to rotate (orbit) or pan (planar); wheel to zoom; double-click to reset.
  var drag = null;
  view.addEventListener('pointerdown', function (e) {
    drag = { x: e.clientX, y: e.clientY }; view.setPointerCapture(e.pointerId); view.classList.add('dragging');
  });
  view.addEventListener('pointermove', function (e) {
    if (!drag) return;
    var dx = e.clientX - drag.x, dy = e.clientY - drag.y;
    drag = { x: e.clientX, y: e.clientY };
    if (planar) { cam.panX += dx; cam.panY += dy; } else {
      cam.yaw -= dx * 0.008;
      cam.pitch = Math.max(-1.55, Math.min(1.55, cam.pitch + dy * 0.008));
    }
    request();
  });
  function endDrag() { drag = null; view.classList.remove('dragging'); }
  view.addEventListener('pointerup', endDrag);
  view.addEventListener('pointercancel', endDrag);
  view.addEventListener('wheel', function (e) {
    e.preventDefault();
    cam.zoom = Math.max(0.05, Math.min(50, cam.zoom * Math.exp(-e.deltaY * 0.0015)));
    request();
  }, { passive: false });
  view.addEventListener('dblclick', function () { cam = { yaw: -0.95, pitch: 0.38, zoom: 1, panX: 0, panY: 0 }; request(); });
  window.addEventListener('resize', function () { effortPlot = null; request(); });

  // The URL fragment: #t=SECONDS opens the page paused at that time; without it the motion plays.
  function fromHash() {
    var m = /(?:^#|&)t=([-+0-9.eE]+)/.exec(location.hash);
    if (m && isFinite(parseFloat(m[1]))) { playing = false; setSample(sampleAt(parseFloat(m[1]))); return true; }
    return false;
  }
  window.addEventListener('hashchange', fromHash);

  /** What a headless check reads: the page ran, where it is, and its kinematics check. */
  function status() {
    document.getElementById('evasolve-status').textContent = JSON.stringify({
      ready: true, samples: N, sample: current, time: time[current], planar: planar,
      up: U, up_source: V.up_source || null, shapes: shapesDrawn, contacts: contactsDrawn,
      fk_max_error: fkError, grasp_payload: grasped, first_draw_ms: firstDrawMs, render_ms: renderMs, errors: window.evasolveErrors ? window.evasolveErrors.length : 0
    });
  }

  var firstDrawMs = null;
  if (!fromHash()) { render(); togglePlay(); } else render();
  firstDrawMs = Math.round(performance.now() - started);
  status();
})();
