#pragma once
// The replay page's HTML, CSS and script (writeReplayHtml puts the data between them).
// A small canvas-2D 3D renderer, written for this page: a perspective camera orbiting a
// target, painter's-order solids (capsules as round-capped strokes, boxes as lit faces),
// shadows on the ground plane, the plan overlay on top. No WebGL (headless browsers may
// lack it), no network, no third-party code.
//
// The page reports on itself for tests: window.onerror counts script errors, and after
// the data is decoded and the first frame drawn, <div id="status"> and document.title
// reads "ok frames=N errors=E" (and the title ends with it). The URL fragment sets the start state, e.g.
// "#t=0.8&paused&az=-2&el=0.3&dist=3" (time in s from the start, camera in rad and m).

namespace romrl::viz::detail {

inline constexpr const char* kReplayHead = R"HTML(<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>loading</title>
<style>
html,body{margin:0;height:100%;background:#1d2126;color:#dfe3e8;font:13px system-ui,sans-serif;overflow:hidden}
#view{display:block;width:100%;height:calc(100% - 42px);cursor:grab;touch-action:none}
#bar{height:42px;display:flex;align-items:center;gap:12px;padding:0 12px;background:#2a3038;box-sizing:border-box;white-space:nowrap}
#bar button{width:64px}
#scrub{flex:1;min-width:80px}
#clock{font-family:monospace;min-width:150px}
#status{position:absolute;right:8px;top:6px;font:11px monospace;color:#8d96a0}
</style>
<script>
var romrlErrors = 0;
window.onerror = function (msg) {
  romrlErrors++;
  var s = document.getElementById('status');
  var text = 'error ' + msg + ' errors=' + romrlErrors;
  if (s) s.textContent = text;
  document.title = text;
};
</script>
</head><body>
<canvas id="view"></canvas>
<div id="bar">
<button id="play" title="play / pause (space)">Pause</button>
<label>speed <select id="speed"><option>0.1</option><option>0.25</option><option>0.5</option><option>1</option><option>2</option><option>4</option></select></label>
<input id="scrub" type="range" min="0" max="0" value="0" step="1" title="scrub (arrow keys step a frame)">
<span id="clock">t = 0.000 s</span>
<label title="the camera follows the pelvis and turns with its heading (mean of the last 0.5 s)"><input id="follow" type="checkbox"> follow pelvis</label>
<label title="planned footsteps and CoM path"><input id="plan" type="checkbox"> plan</label>
</div>
<div id="status">loading</div>
)HTML";

inline constexpr const char* kReplayScript = R"HTML(<script>
(function () {
'use strict';
var M = JSON.parse(document.getElementById('meta').textContent);
var F = M.frames, NB = M.bodies.length, NC = M.contacts.length;
if (!(F > 0)) throw new Error('the replay has no frames');

function bytes(s) {
  var bin = atob(s), n = bin.length, u = new Uint8Array(n);
  for (var i = 0; i < n; i++) u[i] = bin.charCodeAt(i);
  return u;
}
function view(s, n, what) {
  var u = bytes(s);
  if (u.length !== n) throw new Error(what + ': ' + u.length + ' bytes, expected ' + n);
  return new DataView(u.buffer);
}
// ---- decode -----------------------------------------------------------------
var i, k, dv;
var T = new Float32Array(F);
dv = view(M.time, 4 * F, 'time');
for (i = 0; i < F; i++) T[i] = dv.getFloat32(4 * i, true);
var P = new Float32Array(F * NB * 3);
dv = view(M.pos, 2 * P.length, 'positions');
for (i = 0; i < P.length; i++) P[i] = M.offset[i % 3] + M.scale * dv.getInt16(2 * i, true);
var Q = new Float32Array(F * NB * 4);
dv = view(M.quat, 2 * Q.length, 'quaternions');
for (i = 0; i < Q.length; i++) Q[i] = dv.getInt16(2 * i, true) / 32767;
var C = new Float32Array(F * 3);
dv = view(M.com, 2 * C.length, 'com');
for (i = 0; i < C.length; i++) C[i] = M.offset[i % 3] + M.scale * dv.getInt16(2 * i, true);
var K = bytes(M.touch);
if (K.length !== F * NC) throw new Error('contacts: ' + K.length + ' bytes, expected ' + F * NC);
var plans = [];
(function () {
  var u = bytes(M.plans), d = new DataView(u.buffer), n = u.length / 4, j = 0;
  function f() { if (j >= n) throw new Error('plans: truncated'); return d.getFloat32(4 * j++, true); }
  function pts(m) { var a = []; for (var q = 0; q < m; q++) a.push([f(), f(), f()]); return a; }
  while (j < n) { var t = f(), nf = f(), nc = f(); plans.push({t: t, steps: pts(nf), com: pts(nc)}); }
  if (plans.length !== M.planCount) throw new Error('plans: ' + plans.length + ', expected ' + M.planCount);
})();
var t0 = T[0], duration = T[F - 1] - T[0];

// ---- small vector helpers ---------------------------------------------------------
function add(a, b) { return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]; }
function sub(a, b) { return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]; }
function mul(a, s) { return [a[0] * s, a[1] * s, a[2] * s]; }
function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
function cross(a, b) { return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]; }
function norm(a) { var l = Math.sqrt(dot(a, a)) || 1; return mul(a, 1 / l); }
function rot(q, v) {  // q = [w, x, y, z]
  var u = [q[1], q[2], q[3]], t = mul(cross(u, v), 2);
  return add(add(v, mul(t, q[0])), cross(u, t));
}
function qmul(a, b) {
  return [a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3], a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1], a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]];
}
function hex(c) { return [(c >> 16) & 255, (c >> 8) & 255, c & 255]; }
function rgb(c, s, a) {
  var r = Math.min(255, Math.round(c[0] * s)), g = Math.min(255, Math.round(c[1] * s)), b = Math.min(255, Math.round(c[2] * s));
  return a === undefined ? 'rgb(' + r + ',' + g + ',' + b + ')' : 'rgba(' + r + ',' + g + ',' + b + ',' + a + ')';
}
var shapes = M.shapes.map(function (s) {
  return {box: s.k === 1, b: s.b, a: s.a, e: s.e, r: s.r, h: s.h, q: s.q, c: hex(s.c)};
});
var rods = (M.rods || []).map(function (d) { return {ba: d.ba, bb: d.bb, a: d.a, e: d.e, r: d.r, c: hex(d.c)}; });

// ---- the pose at a time: frames interpolated (positions linear, quaternions nlerp) --------
var pos = [], quat = [], touch = new Uint8Array(NC), com = [0, 0, 0], frame = 0;
function frameAt(t) {  // last frame with T ≤ t0 + t
  var lo = 0, hi = F - 1, x = t0 + t;
  if (x <= T[0]) return 0;
  if (x >= T[hi]) return hi;
  while (hi - lo > 1) { var mid = (lo + hi) >> 1; if (T[mid] <= x) lo = mid; else hi = mid; }
  return lo;
}
function setPose(t) {
  var a = frameAt(t), b = Math.min(a + 1, F - 1), x = t0 + t;
  var w = b > a ? Math.max(0, Math.min(1, (x - T[a]) / (T[b] - T[a]))) : 0;
  frame = w > 0.5 ? b : a;
  for (var n = 0; n < NB; n++) {
    var pa = (a * NB + n) * 3, pb = (b * NB + n) * 3, qa = (a * NB + n) * 4, qb = (b * NB + n) * 4;
    pos[n] = [P[pa] + w * (P[pb] - P[pa]), P[pa + 1] + w * (P[pb + 1] - P[pa + 1]), P[pa + 2] + w * (P[pb + 2] - P[pa + 2])];
    var sgn = Q[qa] * Q[qb] + Q[qa + 1] * Q[qb + 1] + Q[qa + 2] * Q[qb + 2] + Q[qa + 3] * Q[qb + 3] < 0 ? -1 : 1;
    var q = [0, 0, 0, 0], l = 0;
    for (var m = 0; m < 4; m++) { q[m] = Q[qa + m] + w * (sgn * Q[qb + m] - Q[qa + m]); l += q[m] * q[m]; }
    l = Math.sqrt(l) || 1;
    quat[n] = [q[0] / l, q[1] / l, q[2] / l, q[3] / l];
  }
  for (var c = 0; c < NC; c++) touch[c] = K[frame * NC + c];
  com = [C[3 * frame], C[3 * frame + 1], C[3 * frame + 2]];
}
function world(b, p) { return add(pos[b], rot(quat[b], p)); }

// The followed body's heading per frame (yaw of its x axis, unwrapped) and its running
// sum: in follow mode the camera turns with the mean heading of the last 0.5 s, so it
// follows a turn but not the pelvis's sway within a step.
var HEADSUM = new Float64Array(F + 1);
(function () {
  var prev = 0;
  for (var f = 0; f < F; f++) {
    var k = (f * NB + M.follow) * 4, x = rot([Q[k], Q[k + 1], Q[k + 2], Q[k + 3]], [1, 0, 0]);
    var h = Math.atan2(x[1], x[0]);
    if (f > 0) { while (h - prev > Math.PI) h -= 2 * Math.PI; while (h - prev < -Math.PI) h += 2 * Math.PI; }
    prev = h;
    HEADSUM[f + 1] = HEADSUM[f] + h;
  }
})();
function headingAt(f) {
  var lo = frameAt(Math.max(0, T[f] - t0 - 0.5));
  return (HEADSUM[f + 1] - HEADSUM[lo]) / (f + 1 - lo);
}

// ---- camera -------------------------------------------------------------------------
var canvas = document.getElementById('view'), g = canvas.getContext('2d');
var cam = {az: M.view.az, el: M.view.el, dist: M.view.dist, target: [0, 0, 0.8]};
var eye, fwd, right, up, focal, W = 1, H = 1;
function setCamera() {
  var ce = Math.cos(cam.el);
  eye = add(cam.target, mul([ce * Math.cos(cam.az), ce * Math.sin(cam.az), Math.sin(cam.el)], cam.dist));
  fwd = norm(sub(cam.target, eye));
  right = norm(cross(fwd, [0, 0, 1]));
  up = cross(right, fwd);
  focal = 0.5 * H / Math.tan(0.5 * 0.75);  // 43° vertical field of view
}
function proj(p) {
  var d = sub(p, eye), z = dot(d, fwd);
  if (z < 0.05) return null;
  return [0.5 * W + focal * dot(d, right) / z, 0.5 * H - focal * dot(d, up) / z, z];
}
var incl = M.incline, nrm = [Math.sin(incl), 0, Math.cos(incl)], e1 = [Math.cos(incl), 0, -Math.sin(incl)], e2 = [0, 1, 0];
function onGround(p, lift) { return add(sub(p, mul(nrm, dot(nrm, p))), mul(nrm, lift || 0)); }
var light = norm([0.35, 0.45, 0.82]);

// ---- drawing ------------------------------------------------------------------------
function poly(pts) {
  g.beginPath();
  g.moveTo(pts[0][0], pts[0][1]);
  for (var j = 1; j < pts.length; j++) g.lineTo(pts[j][0], pts[j][1]);
  g.closePath();
}
function drawGround() {
  var s = 0.5, N = 14, tu = Math.round(dot(cam.target, e1) / s), tv = Math.round(dot(cam.target, e2) / s);
  for (var a = -N; a < N; a++) for (var b = -N; b < N; b++) {
    var u = (tu + a) * s, v = (tv + b) * s, pts = [], ok = true;
    var cs = [[u, v], [u + s, v], [u + s, v + s], [u, v + s]];
    for (var j = 0; j < 4 && ok; j++) { var p = proj(add(mul(e1, cs[j][0]), mul(e2, cs[j][1]))); if (p) pts.push(p); else ok = false; }
    if (!ok) continue;
    var fade = Math.max(0, 1 - Math.hypot(a + 0.5, b + 0.5) / N);
    var dark = ((tu + a) + (tv + b)) & 1;
    g.fillStyle = rgb(dark ? [150, 158, 150] : [196, 204, 194], 0.35 + 0.65 * fade);
    poly(pts);
    g.fill();
  }
}
function hull(p) {  // convex hull of 2-D points (monotone chain)
  p = p.slice().sort(function (a, b) { return a[0] - b[0] || a[1] - b[1]; });
  function turn(o, a, b) { return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]); }
  var lo = [], hi = [], j;
  for (j = 0; j < p.length; j++) { while (lo.length >= 2 && turn(lo[lo.length - 2], lo[lo.length - 1], p[j]) <= 0) lo.pop(); lo.push(p[j]); }
  for (j = p.length - 1; j >= 0; j--) { while (hi.length >= 2 && turn(hi[hi.length - 2], hi[hi.length - 1], p[j]) <= 0) hi.pop(); hi.push(p[j]); }
  lo.pop(); hi.pop();
  return lo.concat(hi);
}
var boxSigns = [[-1, -1, -1], [1, -1, -1], [1, 1, -1], [-1, 1, -1], [-1, -1, 1], [1, -1, 1], [1, 1, 1], [-1, 1, 1]];
var boxFaces = [[0, 3, 2, 1, 2, -1], [4, 5, 6, 7, 2, 1], [0, 1, 5, 4, 1, -1], [2, 3, 7, 6, 1, 1], [0, 4, 7, 3, 0, -1], [1, 2, 6, 5, 0, 1]];
function boxCorners(s) {
  var q = qmul(quat[s.b], s.q), c = world(s.b, s.a), out = [];
  for (var j = 0; j < 8; j++)
    out.push(add(c, rot(q, [boxSigns[j][0] * s.h[0], boxSigns[j][1] * s.h[1], boxSigns[j][2] * s.h[2]])));
  return {q: q, c: c, p: out};
}
var shadow = document.createElement('canvas'), sg = shadow.getContext('2d');
function drawShadows() {  // opaque on a layer, then blended once: overlaps do not darken
  if (shadow.width !== W || shadow.height !== H) { shadow.width = W; shadow.height = H; }
  sg.clearRect(0, 0, W, H);
  sg.fillStyle = sg.strokeStyle = '#14181c';
  sg.lineCap = 'round';
  shapes.forEach(function (s) {
    if (s.box) {
      var bc = boxCorners(s), pts = [];
      for (var j = 0; j < 8; j++) { var p = proj(onGround(bc.p[j], 0.001)); if (!p) return; pts.push(p); }
      var h = hull(pts);
      sg.beginPath(); sg.moveTo(h[0][0], h[0][1]);
      for (var m = 1; m < h.length; m++) sg.lineTo(h[m][0], h[m][1]);
      sg.closePath(); sg.fill();
    } else {
      var a = proj(onGround(world(s.b, s.a), 0.001)), b = proj(onGround(world(s.b, s.e), 0.001));
      if (!a || !b) return;
      sg.lineWidth = Math.max(1, 2 * s.r * focal / (0.5 * (a[2] + b[2])));
      sg.beginPath(); sg.moveTo(a[0], a[1]); sg.lineTo(b[0], b[1]); sg.stroke();
    }
  });
  g.globalAlpha = 0.28;
  g.drawImage(shadow, 0, 0);
  g.globalAlpha = 1;
}
function drawFootsteps(pl) {
  pl.steps.forEach(function (f, j) {
    var p = onGround(f, 0.002), r = 0.06, pts = [];
    var cs = [[r, 0], [0, r], [-r, 0], [0, -r]];
    for (var m = 0; m < 4; m++) { var q = proj(add(p, add(mul(e1, cs[m][0]), mul(e2, cs[m][1])))); if (!q) return; pts.push(q); }
    g.fillStyle = 'rgba(255,204,0,0.85)';
    g.strokeStyle = 'rgba(120,90,0,0.9)';
    g.lineWidth = 1.5;
    poly(pts); g.fill(); g.stroke();
    var c = proj(p);
    g.fillStyle = '#3a2c00';
    g.font = 'bold 11px sans-serif';
    g.textAlign = 'center';
    g.fillText(String(j + 1), c[0], c[1] + 4);
  });
}
function line3(pts, style, width, dots) {
  g.strokeStyle = style; g.lineWidth = width; g.lineCap = 'round'; g.lineJoin = 'round';
  g.beginPath();
  var pen = false;
  pts.forEach(function (p) { var q = proj(p); if (!q) { pen = false; return; } if (pen) g.lineTo(q[0], q[1]); else g.moveTo(q[0], q[1]); pen = true; });
  g.stroke();
  if (dots) pts.forEach(function (p) { var q = proj(p); if (q) { g.fillStyle = style; g.beginPath(); g.arc(q[0], q[1], dots, 0, 7); g.fill(); } });
}
function capsule(items, A, B, r, c) {  // a shaded segment of radius r from A to B (world)
  var a = proj(A), b = proj(B);
  if (!a || !b) return;
  var ax = norm(sub(B, A)), side = Math.sqrt(Math.max(0, 1 - Math.pow(dot(ax, light), 2)));
  var lum = 0.55 + 0.5 * side, w = 2 * r * focal / (0.5 * (a[2] + b[2]));
  items.push({z: 0.5 * (a[2] + b[2]), draw: function () {
    g.lineCap = 'round';
    g.beginPath(); g.moveTo(a[0], a[1]); g.lineTo(b[0], b[1]);
    g.strokeStyle = rgb(c, 0.45); g.lineWidth = w + 2; g.stroke();
    g.strokeStyle = rgb(c, lum); g.lineWidth = w; g.stroke();
    g.beginPath(); g.moveTo(a[0] - 0.18 * w, a[1] - 0.18 * w); g.lineTo(b[0] - 0.18 * w, b[1] - 0.18 * w);
    g.strokeStyle = rgb(c, lum * 1.25, 0.7); g.lineWidth = 0.3 * w; g.stroke();
  }});
}
function drawRobot() {
  var items = [];
  shapes.forEach(function (s) {
    if (s.box) {
      var bc = boxCorners(s), pp = [];
      for (var j = 0; j < 8; j++) { pp.push(proj(bc.p[j])); if (!pp[j]) return; }
      boxFaces.forEach(function (f) {
        var ax = [0, 0, 0]; ax[f[4]] = f[5];
        var n = rot(bc.q, ax), fc = [0, 0, 0];
        for (var m = 0; m < 4; m++) fc = add(fc, mul(bc.p[f[m]], 0.25));
        if (dot(n, sub(fc, eye)) >= 0) return;  // facing away
        var lum = 0.5 + 0.6 * Math.max(0, dot(n, light));
        var z = 0.25 * (pp[f[0]][2] + pp[f[1]][2] + pp[f[2]][2] + pp[f[3]][2]);
        items.push({z: z, draw: function () {
          poly([pp[f[0]], pp[f[1]], pp[f[2]], pp[f[3]]]);
          g.fillStyle = rgb(s.c, lum); g.fill();
          g.strokeStyle = rgb(s.c, 0.45); g.lineWidth = 1; g.stroke();
        }});
      });
    } else {
      capsule(items, world(s.b, s.a), world(s.b, s.e), s.r, s.c);
    }
  });
  rods.forEach(function (d) { capsule(items, world(d.ba, d.a), world(d.bb, d.e), d.r, d.c); });
  M.contacts.forEach(function (c, j) {
    var p = proj(world(c.b, c.p));
    if (!p) return;
    var r = Math.max(3, 0.014 * focal / p[2]), on = touch[j];
    items.push({z: p[2] - 0.05, draw: function () {
      g.beginPath(); g.arc(p[0], p[1], r, 0, 7);
      g.fillStyle = on ? '#e8312a' : 'rgba(255,255,255,0.85)'; g.fill();
      g.strokeStyle = on ? '#5a0c08' : '#30343a'; g.lineWidth = 1.5; g.stroke();
    }});
  });
  items.sort(function (x, y) { return y.z - x.z; });
  items.forEach(function (it) { it.draw(); });
}
function planAt(t) {
  var x = t0 + t, best = null;
  for (var j = 0; j < plans.length && plans[j].t <= x + 1e-6; j++) best = plans[j];
  return best;
}
function drawHud(t) {
  g.textAlign = 'left';
  g.font = 'bold 15px system-ui,sans-serif';
  g.fillStyle = '#1d2126';
  var lines = [M.title], y = 22;
  M.info.forEach(function (kv) { lines.push(kv[0] + ': ' + kv[1]); });
  lines.push('t = ' + (t0 + t).toFixed(3) + ' s   frame ' + (frame + 1) + ' / ' + F);
  var wide = 280;  // the panel fits its longest line
  lines.forEach(function (s, j) {
    g.font = (j === 0 ? 'bold 14px' : '12px') + ' system-ui,sans-serif';
    wide = Math.max(wide, g.measureText(s).width + 16);
  });
  g.fillStyle = 'rgba(29,33,38,0.72)';
  g.fillRect(8, 6, Math.min(wide, W - 16), 10 + 17 * lines.length);
  lines.forEach(function (s, j) {
    g.font = (j === 0 ? 'bold 14px' : '12px') + ' system-ui,sans-serif';
    g.fillStyle = j === 0 ? '#ffffff' : '#d0d6dc';
    g.fillText(s, 16, y); y += 17;
  });
  if (showPlan.checked) {
    var lx = W - 300, ly = H - 54;
    g.font = '12px system-ui,sans-serif';
    g.fillStyle = 'rgba(29,33,38,0.72)'; g.fillRect(lx, ly, 292, 46);
    g.fillStyle = '#ffcc00'; g.fillText('\u25c6 planned footsteps', lx + 10, ly + 18);
    g.fillStyle = '#40e08c'; g.fillText('\u2014 planned CoM', lx + 10, ly + 36);
    g.fillStyle = '#ff5a4e'; g.fillText('\u25cf contact point down', lx + 150, ly + 18);
    g.fillStyle = '#ffffff'; g.fillText('\u2014 CoM, last second', lx + 150, ly + 36);
  }
}
function draw(t) {
  setPose(t);
  if (follow.checked) {
    var p = pos[M.follow];
    cam.target = [p[0], p[1], p[2] - 0.4];
    cam.az = cam.azRel + headingAt(frame);
  }
  setCamera();
  var sky = g.createLinearGradient(0, 0, 0, H);
  sky.addColorStop(0, '#9fb8cf'); sky.addColorStop(1, '#e4ebf0');
  g.fillStyle = sky; g.fillRect(0, 0, W, H);
  drawGround();
  var pl = showPlan.checked ? planAt(t) : null;
  if (pl) drawFootsteps(pl);
  drawShadows();
  drawRobot();
  // The CoM over the last second, then the plan's CoM path, on top.
  var trail = [], a = frameAt(Math.max(0, t - 1.0));
  for (var j = a; j <= frame; j++) trail.push([C[3 * j], C[3 * j + 1], C[3 * j + 2]]);
  if (showPlan.checked && trail.length > 1) line3(trail, 'rgba(255,255,255,0.9)', 2, 0);
  if (pl) line3(pl.com, '#40e08c', 3, 2.5);
  drawHud(t);
  clock.textContent = 't = ' + (t0 + t).toFixed(3) + ' s';
  scrub.value = String(frame);
}

// ---- controls -------------------------------------------------------------------------
var play = document.getElementById('play'), speed = document.getElementById('speed');
var scrub = document.getElementById('scrub'), clock = document.getElementById('clock');
var follow = document.getElementById('follow'), showPlan = document.getElementById('plan');
var cur = 0, playing = M.view.autoplay, last = null;
scrub.max = String(F - 1);
follow.checked = M.view.follow;
showPlan.checked = M.view.plan;
speed.value = String(M.view.speed);
if (speed.selectedIndex < 0) speed.value = '1';
(location.hash || '').replace(/^#/, '').split('&').forEach(function (kv) {
  var p = kv.split('='), v = parseFloat(p[1]);
  if (p[0] === 't' && isFinite(v)) cur = Math.max(0, Math.min(duration, v));
  if (p[0] === 'paused') playing = false;
  if (p[0] === 'az' && isFinite(v)) cam.az = v;
  if (p[0] === 'el' && isFinite(v)) cam.el = v;
  if (p[0] === 'dist' && isFinite(v)) cam.dist = v;
  if (p[0] === 'nofollow') follow.checked = false;
});
function resize() {
  var r = window.devicePixelRatio || 1;
  W = Math.max(1, Math.round(canvas.clientWidth * r));
  H = Math.max(1, Math.round(canvas.clientHeight * r));
  canvas.width = W; canvas.height = H;
  g.setTransform(1, 0, 0, 1, 0, 0);
}
function redraw() { draw(cur); }
function setPlaying(p) { playing = p; play.textContent = p ? 'Pause' : 'Play'; last = null; }
play.onclick = function () { if (!playing && cur >= duration) cur = 0; setPlaying(!playing); };
scrub.oninput = function () { cur = T[parseInt(scrub.value, 10)] - t0; redraw(); };
showPlan.onchange = redraw;
follow.onchange = function () { if (follow.checked) cam.azRel = cam.az - headingAt(frame); redraw(); };
window.addEventListener('keydown', function (e) {
  if (e.key === ' ') { play.onclick(); e.preventDefault(); }
  if (e.key === 'ArrowRight' || e.key === 'ArrowLeft') {
    setPlaying(false);
    cur = T[Math.max(0, Math.min(F - 1, frame + (e.key === 'ArrowRight' ? 1 : -1)))] - t0;
    redraw();
  }
});
var drag = null;
canvas.addEventListener('pointerdown', function (e) {
  drag = {x: e.clientX, y: e.clientY, pan: e.button !== 0 || e.shiftKey};
  canvas.setPointerCapture(e.pointerId);
  canvas.style.cursor = 'grabbing';
});
canvas.addEventListener('pointermove', function (e) {
  if (!drag) return;
  var dx = e.clientX - drag.x, dy = e.clientY - drag.y;
  drag.x = e.clientX; drag.y = e.clientY;
  if (drag.pan) {  // pans the target (and stops following)
    follow.checked = false;
    var k = cam.dist * 0.0015;
    cam.target = add(cam.target, add(mul(right, -dx * k), mul(up, dy * k)));
  } else {
    if (follow.checked) cam.azRel -= dx * 0.008; else cam.az -= dx * 0.008;
    cam.el = Math.max(0.03, Math.min(1.55, cam.el + dy * 0.006));
  }
  redraw();
});
canvas.addEventListener('pointerup', function () { drag = null; canvas.style.cursor = 'grab'; });
canvas.addEventListener('contextmenu', function (e) { e.preventDefault(); });
canvas.addEventListener('wheel', function (e) {
  cam.dist = Math.max(0.4, Math.min(40, cam.dist * Math.exp(0.0015 * e.deltaY)));
  e.preventDefault();
  redraw();
}, {passive: false});
window.addEventListener('resize', function () { resize(); redraw(); });
function tick(now) {
  if (playing) {
    if (last !== null) {
      cur += Math.min(0.1, (now - last) / 1000) * parseFloat(speed.value);
      if (cur > duration) cur = 0;  // loop
    }
    last = now;
    redraw();
  }
  requestAnimationFrame(tick);
}
cam.azRel = cam.az - headingAt(frameAt(cur));  // the azimuth relative to the heading, when following
if (!follow.checked) {  // a fixed camera looks at the start
  var p0 = [P[3 * M.follow], P[3 * M.follow + 1], P[3 * M.follow + 2]];
  cam.target = [p0[0], p0[1], p0[2] - 0.4];
}
setPlaying(playing);
resize();
redraw();
var ok = 'ok frames=' + F + ' errors=' + romrlErrors;
document.getElementById('status').textContent = ok;
document.title = M.title + ' (' + ok + ')';
requestAnimationFrame(tick);
})();
</script>
</body></html>
)HTML";

}  // namespace romrl::viz::detail
