/* jawsim view: the viewer's script. It reads the run's data (the JSON element #jawsim-data
 * that src/output/view.c writes), builds a three.js scene in the model frame (x anterior,
 * y left, z up, millimetres; the scene's world frame is the model frame), and links a time
 * slider, playback, camera presets, layer switches and canvas plots.
 *
 * window.jawsimView (created in the page's head, which also collects console errors):
 *   ready          true once the page is built
 *   webgl          false when the browser offers no WebGL (the plots still work)
 *   frameCount     frames of the trace
 *   frame, time_s  the frame shown and its time, s
 *   seek(t_s)      show the frame nearest to time t_s; returns the frame index
 *   mandibleMatrix() the mandible's matrixWorld in the model frame: 16 numbers,
 *                  column-major (three.js Matrix4.elements), the rotation R(q) of the
 *                  trace's quaternion (w, x, y, z) and its position p composed in doubles:
 *                  R = [1-2(y^2+z^2), 2(xy-wz), 2(xz+wy); 2(xy+wz), 1-2(x^2+z^2), 2(yz-wx);
 *                       2(xz-wy), 2(yz+wx), 1-2(x^2+y^2)]
 *   play(), pause(), setSpeed(x), setView(name)
 *   errors         console errors and uncaught exceptions, as strings
 * URL hash (key=value, joined by &): seek=T (time shown, s), view=oblique|sagittal|frontal|
 * occlusal, test=T1,T2,... (test mode: for each time, seek, render and record into
 * <pre id="jawsim-test-report"> a JSON report: frame, time, matrix, the canvas's
 * non-background pixels and an FNV-1a checksum of its pixels, and the errors). */
(function () {
  "use strict";
  const V = window.jawsimView || (window.jawsimView = { ready: false, errors: [] });
  const D = JSON.parse(document.getElementById("jawsim-data").textContent);
  const N = D.frames;
  const T = D.time_s;
  const T0 = T[0];
  const T1 = T[N - 1];
  const BG = [26, 31, 39]; /* the 3D view's clear colour, 0..255 */
  const HASH = parseHash(location.hash);
  V.frameCount = N;
  V.frame = 0;
  V.time_s = T0;

  /* ---- helpers ---- */

  function parseHash(h) {
    const out = {};
    h.replace(/^#/, "")
      .split("&")
      .forEach((kv) => {
        if (!kv) return;
        const i = kv.indexOf("=");
        const k = decodeURIComponent(i < 0 ? kv : kv.slice(0, i));
        out[k] = i < 0 ? "" : decodeURIComponent(kv.slice(i + 1));
      });
    return out;
  }
  function bytes(s) {
    const bin = atob(s);
    const u = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; ++i) u[i] = bin.charCodeAt(i);
    return u;
  }
  /* little-endian float32 / uint32 arrays (the writer's byte order, whatever the host's) */
  function f32(s) {
    const u = bytes(s);
    const dv = new DataView(u.buffer);
    const out = new Float32Array(u.length >> 2);
    for (let i = 0; i < out.length; ++i) out[i] = dv.getFloat32(4 * i, true);
    return out;
  }
  function u32(s) {
    const u = bytes(s);
    const dv = new DataView(u.buffer);
    const out = new Uint32Array(u.length >> 2);
    for (let i = 0; i < out.length; ++i) out[i] = dv.getUint32(4 * i, true);
    return out;
  }
  /* the frame nearest to time t */
  function frameAt(t) {
    if (!(t > T0)) return 0;
    if (t >= T1) return N - 1;
    let lo = 0;
    let hi = N - 1;
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (T[mid] < t) lo = mid + 1;
      else hi = mid;
    }
    if (lo > 0 && t - T[lo - 1] < T[lo] - t) --lo;
    return lo;
  }
  function clamp01(x) {
    return x < 0 ? 0 : x > 1 ? 1 : x;
  }
  function lerp3(stops, x) {
    x = clamp01(x) * (stops.length - 1);
    const i = Math.min(stops.length - 2, Math.floor(x));
    const f = x - i;
    const a = stops[i];
    const b = stops[i + 1];
    return [a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f];
  }
  const ACT_STOPS = [
    [0.42, 0.5, 0.64],
    [0.72, 0.42, 0.5],
    [1.0, 0.12, 0.08],
  ];
  const FORCE_STOPS = [
    [0.25, 0.75, 1.0],
    [1.0, 0.85, 0.2],
    [1.0, 0.15, 0.1],
  ];
  const HEAT_STOPS = [
    [0.13, 0.15, 0.2],
    [0.18, 0.28, 0.58],
    [0.6, 0.25, 0.6],
    [0.97, 0.45, 0.2],
    [1.0, 0.93, 0.5],
  ];
  function css(c) {
    return "rgb(" + Math.round(c[0] * 255) + "," + Math.round(c[1] * 255) + "," + Math.round(c[2] * 255) + ")";
  }
  function gradientCss(stops) {
    return "linear-gradient(to right," + stops.map(css).join(",") + ")";
  }
  function fmt(x, d) {
    return x === null || x === undefined || !isFinite(x) ? "-" : x.toFixed(d);
  }
  function muscleLabel(name) {
    return name
      .replace(/^right_/, "R ")
      .replace(/^left_/, "L ")
      .replace(/_/g, " ")
      .replace("superficial", "sup.")
      .replace("inferior", "inf.")
      .replace("superior", "sup.")
      .replace("posterior", "post.")
      .replace("anterior", "ant.")
      .replace("lateral", "lat.")
      .replace("medial", "med.");
  }
  function norm3(a, i, b, j) {
    const x = a[i] - b[j];
    const y = a[i + 1] - b[j + 1];
    const z = a[i + 2] - b[j + 2];
    return Math.sqrt(x * x + y * y + z * z);
  }

  /* ---- the rigid motion of the bodies ---- */

  /* pose of dynamic slot s at frame f: [x, y, z, qw, qx, qy, qz] at D.poses[s][7f..] */
  function setPoseMatrix(m4, s, f) {
    const P = D.poses[s];
    const o = 7 * f;
    const x = P[o];
    const y = P[o + 1];
    const z = P[o + 2];
    const w = P[o + 3];
    const a = P[o + 4];
    const b = P[o + 5];
    const c = P[o + 6];
    m4.set(
      1 - 2 * (b * b + c * c), 2 * (a * b - w * c), 2 * (a * c + w * b), x,
      2 * (a * b + w * c), 1 - 2 * (a * a + c * c), 2 * (b * c - w * a), y,
      2 * (a * c - w * b), 2 * (b * c + w * a), 1 - 2 * (a * a + b * b), z,
      0, 0, 0, 1
    );
  }
  /* a rest point (x, y, z) of dynamic slot s (or of a static body: s < 0) at frame f */
  function posePoint(s, f, x, y, z, out) {
    if (s < 0) {
      out.set(x, y, z);
      return out;
    }
    const P = D.poses[s];
    const o = 7 * f;
    const w = P[o + 3];
    const a = P[o + 4];
    const b = P[o + 5];
    const c = P[o + 6];
    out.set(
      (1 - 2 * (b * b + c * c)) * x + 2 * (a * b - w * c) * y + 2 * (a * c + w * b) * z + P[o],
      2 * (a * b + w * c) * x + (1 - 2 * (a * a + c * c)) * y + 2 * (b * c - w * a) * z + P[o + 1],
      2 * (a * c - w * b) * x + 2 * (b * c + w * a) * y + (1 - 2 * (a * a + b * b)) * z + P[o + 2]
    );
    return out;
  }

  /* ---- scene (built with or without WebGL; only drawing needs it) ---- */

  function probeWebGL() {
    try {
      const c = document.createElement("canvas");
      return !!(window.WebGLRenderingContext && (c.getContext("webgl") || c.getContext("experimental-webgl")));
    } catch (e) {
      return false;
    }
  }
  const webgl = probeWebGL();
  V.webgl = webgl;
  const canvas = document.getElementById("gl");
  const stage = document.getElementById("stage");
  let renderer = null;
  if (webgl) {
    renderer = new THREE.WebGLRenderer({ canvas: canvas, antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setClearColor(new THREE.Color(BG[0] / 255, BG[1] / 255, BG[2] / 255), 1);
  } else {
    document.getElementById("nogl").hidden = false;
  }
  const scene = new THREE.Scene();
  const camera = new THREE.PerspectiveCamera(32, 1, 1, 10000);
  camera.up.set(0, 0, 1);
  scene.add(camera);
  scene.add(new THREE.AmbientLight(0xffffff, 0.32));
  scene.add(new THREE.HemisphereLight(0xffffff, 0x3a4350, 0.4));
  const headlight = new THREE.DirectionalLight(0xffffff, 0.72);
  headlight.position.set(0.35, 0.6, 0.2);
  camera.add(headlight);
  const lightTarget = new THREE.Object3D();
  scene.add(lightTarget);
  headlight.target = lightTarget;

  /* bodies: one group each, its matrix the pose (static bodies: identity) */
  const bodyGroups = D.bodies.map((b) => {
    const g = new THREE.Group();
    g.name = b.name;
    g.matrixAutoUpdate = false;
    scene.add(g);
    return g;
  });
  const mandibleGroup = bodyGroups[D.mandible_body];

  /* meshes */
  const KIND = {
    bone: { color: 0xe6d8bd, opacity: 0.2, shininess: 12 },
    teeth: { color: 0xf6f1e4, opacity: 0.5, shininess: 60 },
    fossa: { color: 0x8fb9e0, opacity: 0.42, shininess: 20 },
  };
  const bbox = new THREE.Box3();
  const meshObjects = D.meshes.map((m) => {
    const g = new THREE.BufferGeometry();
    const pos = f32(m.positions);
    let idx = u32(m.indices);
    if (m.vertices < 65536) idx = Uint16Array.from(idx);
    g.setAttribute("position", new THREE.BufferAttribute(pos, 3));
    g.setIndex(new THREE.BufferAttribute(idx, 1));
    g.computeVertexNormals();
    g.computeBoundingBox();
    bbox.union(g.boundingBox);
    const k = KIND[m.kind] || KIND.bone;
    const moving = D.bodies[m.body].slot >= 0;
    const mat = new THREE.MeshPhongMaterial({
      color: k.color,
      shininess: k.shininess,
      specular: 0x222222,
      transparent: !moving,
      opacity: moving ? 1 : k.opacity,
      depthWrite: moving,
      side: moving ? THREE.FrontSide : THREE.DoubleSide,
    });
    const obj = new THREE.Mesh(g, mat);
    obj.name = m.name;
    bodyGroups[m.body].add(obj);
    return obj;
  });
  /* what the camera frames: the meshes and the muscle paths at rest */
  D.muscles.forEach((m) =>
    m.fibres.forEach((fb) => {
      for (let k = 0; k + 3 < fb.length; k += 4) bbox.expandByPoint(new THREE.Vector3(fb[k + 1], fb[k + 2], fb[k + 3]));
    })
  );
  const center = bbox.isEmpty() ? new THREE.Vector3() : bbox.getCenter(new THREE.Vector3());
  const radius = bbox.isEmpty() ? 100 : Math.max(20, 0.5 * bbox.getSize(new THREE.Vector3()).length());
  lightTarget.position.copy(center);

  /* muscles: one rod (unit cylinder along y, scaled) per fibre segment */
  const ROD_MM = 0.55;
  const rodGeometry = new THREE.CylinderBufferGeometry(1, 1, 1, 8, 1, true);
  const muscleLayer = new THREE.Group();
  scene.add(muscleLayer);
  const muscles = D.muscles.map((m) => {
    const mat = new THREE.MeshLambertMaterial({ color: 0x8899aa });
    const segs = [];
    m.fibres.forEach((fb) => {
      for (let k = 0; k + 4 < fb.length; k += 4) {
        const rod = new THREE.Mesh(rodGeometry, mat);
        muscleLayer.add(rod);
        segs.push({ rod: rod, a: fb.slice(k, k + 4), b: fb.slice(k + 4, k + 8) });
      }
    });
    return { def: m, mat: mat, segs: segs };
  });

  /* contact points: a pool of spheres, drawn over everything */
  const C = D.contacts;
  const cxyzf = C ? f32(C.xyzf) : new Float32Array(0);
  const contactLayer = new THREE.Group();
  scene.add(contactLayer);
  const sphereGeometry = new THREE.SphereBufferGeometry(1, 14, 10);
  const NBUCKET = 24;
  const forceMats = [];
  for (let i = 0; i < NBUCKET; ++i) {
    const c = lerp3(FORCE_STOPS, i / (NBUCKET - 1));
    forceMats.push(
      new THREE.MeshPhongMaterial({
        color: new THREE.Color(c[0], c[1], c[2]),
        emissive: new THREE.Color(c[0] * 0.35, c[1] * 0.35, c[2] * 0.35),
        shininess: 40,
        transparent: true,
        opacity: 1,
        depthTest: false,
        depthWrite: false,
      })
    );
  }
  const spheres = [];
  let contactsShown = 0;
  function contactRadius(f) {
    const fmax = C && C.max_force_N > 0 ? C.max_force_N : 1;
    return 0.45 + 1.5 * Math.sqrt(clamp01(f / fmax));
  }

  /* trails: the incisal and condyle points' paths, the past part bright, drawn over all */
  const TRAILS = [
    { key: "incisal", label: "incisal point", color: 0xffd54a },
    { key: "condyle_left", label: "left condyle", color: 0x4dd0e1 },
    { key: "condyle_right", label: "right condyle", color: 0xf06292 },
  ];
  const trailLayer = new THREE.Group();
  scene.add(trailLayer);
  const markerGeometry = new THREE.SphereBufferGeometry(1, 12, 8);
  const trails = TRAILS.map((tr, i) => {
    const src = D.points[tr.key];
    const attr = new THREE.BufferAttribute(Float32Array.from(src), 3);
    const gAll = new THREE.BufferGeometry();
    gAll.setAttribute("position", attr);
    const gPast = new THREE.BufferGeometry();
    gPast.setAttribute("position", attr);
    const common = { color: tr.color, transparent: true, depthTest: false, depthWrite: false };
    const all = new THREE.Line(gAll, new THREE.LineBasicMaterial(Object.assign({ opacity: 0.28 }, common)));
    const past = new THREE.Line(gPast, new THREE.LineBasicMaterial(Object.assign({ opacity: 1 }, common)));
    const marker = new THREE.Mesh(markerGeometry, new THREE.MeshBasicMaterial(Object.assign({ opacity: 0.95 }, common)));
    marker.scale.setScalar(0.9);
    all.renderOrder = 8;
    past.renderOrder = 9;
    marker.renderOrder = 11 + i;
    trailLayer.add(all, past, marker);
    return { src: src, past: past, marker: marker };
  });

  /* ---- showing a frame ---- */

  const tmpA = new THREE.Vector3();
  const tmpB = new THREE.Vector3();
  const Y = new THREE.Vector3(0, 1, 0);
  let cur = -1;

  function showBodies(f) {
    D.bodies.forEach((b, i) => {
      if (b.slot >= 0) setPoseMatrix(bodyGroups[i].matrix, b.slot, f);
      bodyGroups[i].matrixWorldNeedsUpdate = true;
    });
    scene.updateMatrixWorld(true);
  }
  function showMuscles(f) {
    muscles.forEach((m) => {
      const a = m.def.activation ? m.def.activation[f] : 0;
      const c = lerp3(ACT_STOPS, a);
      m.mat.color.setRGB(c[0], c[1], c[2]);
      m.mat.emissive.setRGB(c[0] * 0.3, c[1] * 0.3, c[2] * 0.3);
      m.segs.forEach((s) => {
        posePoint(s.a[0], f, s.a[1], s.a[2], s.a[3], tmpA);
        posePoint(s.b[0], f, s.b[1], s.b[2], s.b[3], tmpB);
        const rod = s.rod;
        rod.position.addVectors(tmpA, tmpB).multiplyScalar(0.5);
        tmpB.sub(tmpA);
        const len = tmpB.length();
        if (len > 1e-9) rod.quaternion.setFromUnitVectors(Y, tmpB.multiplyScalar(1 / len));
        rod.scale.set(ROD_MM, Math.max(len, 1e-6), ROD_MM);
      });
    });
  }
  function showContacts(f) {
    let n = 0;
    if (C) {
      const kf = f - (f % C.stride);
      const s = C.start[kf];
      const e = C.start[kf + 1];
      n = e - s;
      for (let i = 0; i < n; ++i) {
        if (i >= spheres.length) {
          const m = new THREE.Mesh(sphereGeometry, forceMats[0]);
          m.renderOrder = 10;
          contactLayer.add(m);
          spheres.push(m);
        }
        const o = 4 * (s + i);
        const sp = spheres[i];
        const fN = cxyzf[o + 3];
        sp.visible = true;
        sp.position.set(cxyzf[o], cxyzf[o + 1], cxyzf[o + 2]);
        sp.scale.setScalar(contactRadius(fN));
        sp.material = forceMats[Math.round(clamp01(fN / (C.max_force_N || 1)) * (NBUCKET - 1))];
      }
    }
    for (let i = n; i < spheres.length; ++i) spheres[i].visible = false;
    contactsShown = n;
  }
  function showTrails(f) {
    trails.forEach((t) => {
      t.past.geometry.setDrawRange(0, f + 1);
      t.marker.position.set(t.src[3 * f], t.src[3 * f + 1], t.src[3 * f + 2]);
    });
  }
  function showFrame(f) {
    f = Math.max(0, Math.min(N - 1, f | 0));
    cur = f;
    V.frame = f;
    V.time_s = T[f];
    showBodies(f);
    showMuscles(f);
    showContacts(f);
    showTrails(f);
    scene.updateMatrixWorld(true);
    slider.value = String(f);
    timeLabel.textContent = "t = " + T[f].toFixed(3) + " s   frame " + f + " / " + (N - 1);
    updateReadout(f);
    plots.forEach((p) => p.cursor(f));
    requestRender();
  }

  /* ---- rendering ---- */

  let renderQueued = false;
  function resize() {
    const w = Math.max(1, stage.clientWidth);
    const h = Math.max(1, stage.clientHeight);
    camera.aspect = w / h;
    camera.updateProjectionMatrix();
    if (renderer) renderer.setSize(w, h, false);
  }
  function renderNow() {
    renderQueued = false;
    if (renderer) renderer.render(scene, camera);
  }
  function requestRender() {
    if (renderQueued) return;
    renderQueued = true;
    requestAnimationFrame(renderNow);
  }

  /* ---- camera ---- */

  let controls = null;
  if (THREE.OrbitControls) {
    controls = new THREE.OrbitControls(camera, canvas);
    controls.enableKeys = false;
    controls.enableDamping = false;
    controls.screenSpacePanning = true;
    controls.addEventListener("change", requestRender);
  } else {
    console.error("jawsim view: THREE.OrbitControls is missing");
  }
  const VIEWS = {
    oblique: [0.85, -0.8, 0.42],
    sagittal: [0, -1, 0],
    frontal: [1, 0, 0],
    occlusal: [-0.16, 0, 1],
  };
  function setView(name) {
    const d = VIEWS[name] || VIEWS.oblique;
    const dir = new THREE.Vector3(d[0], d[1], d[2]).normalize();
    /* the bounding sphere within the narrower of the two fields of view */
    const vhalf = (camera.fov * Math.PI) / 360;
    const hhalf = Math.atan(Math.tan(vhalf) * camera.aspect);
    const dist = (radius / Math.sin(Math.min(vhalf, hhalf))) * 0.9;
    const target = center.clone();
    if (name === "occlusal") {
      /* the lower arch: centred on the mandible's teeth at rest */
      const lower = meshObjects.filter((o, i) => D.meshes[i].kind === "teeth" && D.bodies[D.meshes[i].body].slot >= 0);
      if (lower.length) {
        const b = new THREE.Box3();
        lower.forEach((o) => b.union(o.geometry.boundingBox));
        b.getCenter(target);
      }
    }
    camera.position.copy(target).addScaledVector(dir, name === "occlusal" ? dist * 0.85 : dist);
    camera.near = Math.max(0.5, dist / 100);
    camera.far = dist * 10;
    camera.updateProjectionMatrix();
    if (controls) {
      controls.target.copy(target);
      controls.update();
    } else {
      camera.lookAt(target);
    }
    lightTarget.position.copy(target);
    document.querySelectorAll("#bar [data-view]").forEach((b) => b.classList.toggle("on", b.dataset.view === name));
    requestRender();
  }

  /* ---- plots ---- */

  const plotBox = document.getElementById("plots");
  const plots = [];
  function niceStep(range, n) {
    const raw = range / Math.max(1, n);
    const p = Math.pow(10, Math.floor(Math.log10(raw)));
    const m = raw / p;
    return (m < 1.5 ? 1 : m < 3 ? 2 : m < 7 ? 5 : 10) * p;
  }
  /* A plot over time: kind "lines" (series: {label, color, data}) or "heat" (rows: {label,
   * data}, colour over 0..vmax). Click or drag to seek. */
  /* one left margin for every plot, so that their time axes line up: room for the heat
   * maps' row labels */
  const measure = document.createElement("canvas").getContext("2d");
  measure.font = "9px system-ui, sans-serif";
  let labelW = 0;
  D.regions.forEach((r) => (labelW = Math.max(labelW, measure.measureText(r.name).width)));
  D.muscles.forEach((m) => (labelW = Math.max(labelW, measure.measureText(muscleLabel(m.name)).width)));
  const PLOT_LEFT = Math.max(40, Math.ceil(labelW) + 8);
  function Plot(opt) {
    const wrap = document.createElement("div");
    wrap.className = "plot";
    wrap.style.flex = (opt.weight || 1) + " 1 0";
    const cv = document.createElement("canvas");
    wrap.appendChild(cv);
    plotBox.appendChild(wrap);
    const self = { opt: opt, cv: cv, wrap: wrap, img: null, f: 0 };
    const M = { l: PLOT_LEFT, r: 10, t: 20, b: 18 };
    function xOf(t, w) {
      return M.l + ((t - T0) / (T1 - T0 || 1)) * (w - M.l - M.r);
    }
    function tOf(x, w) {
      return T0 + ((x - M.l) / (w - M.l - M.r)) * (T1 - T0);
    }
    self.draw = function () {
      const dpr = window.devicePixelRatio || 1;
      const w = Math.max(50, wrap.clientWidth);
      const h = Math.max(40, wrap.clientHeight);
      cv.width = Math.round(w * dpr);
      cv.height = Math.round(h * dpr);
      const g = cv.getContext("2d");
      g.setTransform(dpr, 0, 0, dpr, 0, 0);
      g.fillStyle = "#1d222a";
      g.fillRect(0, 0, w, h);
      g.font = "11px system-ui, sans-serif";
      g.fillStyle = "#d8dde5";
      g.textBaseline = "top";
      g.fillText(opt.title, M.l, 3);
      const pw = w - M.l - M.r;
      const ph = h - M.t - M.b;
      /* time axis */
      g.strokeStyle = "#313844";
      g.fillStyle = "#8a94a3";
      g.lineWidth = 1;
      const ts = niceStep(T1 - T0 || 1, pw / 70);
      g.textBaseline = "top";
      g.textAlign = "center";
      for (let t = Math.ceil(T0 / ts) * ts; t <= T1 + 1e-9; t += ts) {
        const x = Math.round(xOf(t, w)) + 0.5;
        g.beginPath();
        g.moveTo(x, M.t);
        g.lineTo(x, M.t + ph);
        g.stroke();
        const label = t.toFixed(ts < 0.1 ? 2 : 1) + (t + ts > T1 + 1e-9 ? " s" : "");
        const half = g.measureText(label).width / 2;
        g.textAlign = x + half > w - 1 ? "right" : "center";
        g.fillText(label, g.textAlign === "right" ? w - 1 : x, M.t + ph + 3);
      }
      g.textAlign = "left";
      if (opt.empty) {
        g.fillStyle = "#8a94a3";
        g.textBaseline = "middle";
        g.fillText(opt.empty, M.l + 8, M.t + ph / 2);
      } else if (opt.kind === "lines") {
        let lo = 0;
        let hi = 0;
        opt.series.forEach((s) => {
          for (let i = 0; i < N; ++i) {
            const v = s.data[i];
            if (v < lo) lo = v;
            if (v > hi) hi = v;
          }
        });
        if (hi - lo < 1e-9) hi = lo + 1;
        hi += 0.05 * (hi - lo);
        self.lo = lo;
        self.hi = hi;
        const ys = niceStep(hi - lo, ph / 28);
        g.textAlign = "right";
        g.textBaseline = "middle";
        for (let v = Math.ceil(lo / ys) * ys; v <= hi; v += ys) {
          const y = Math.round(M.t + ph - ((v - lo) / (hi - lo)) * ph) + 0.5;
          g.strokeStyle = "#313844";
          g.beginPath();
          g.moveTo(M.l, y);
          g.lineTo(M.l + pw, y);
          g.stroke();
          g.fillStyle = "#8a94a3";
          g.fillText(String(+v.toFixed(6)), M.l - 4, y);
        }
        g.textAlign = "left";
        /* each series: per pixel column its min and max, so no peak is lost */
        opt.series.forEach((s) => {
          g.strokeStyle = s.color;
          g.lineWidth = 1.4;
          g.beginPath();
          let col = -1;
          let mn = 0;
          let mx = 0;
          const yOf = (v) => M.t + ph - ((v - lo) / (hi - lo)) * ph;
          const flush = () => {
            if (col < 0) return;
            g.lineTo(col + 0.5, yOf(mn));
            if (mx !== mn) g.lineTo(col + 0.5, yOf(mx));
          };
          for (let i = 0; i < N; ++i) {
            const c = Math.floor(xOf(T[i], w));
            const v = s.data[i];
            if (c !== col) {
              flush();
              if (col < 0) g.moveTo(c + 0.5, yOf(v));
              col = c;
              mn = mx = v;
            } else {
              if (v < mn) mn = v;
              if (v > mx) mx = v;
            }
          }
          flush();
          g.stroke();
        });
        /* legend, right-aligned on the title's line */
        let lx = w - M.r;
        opt.series.forEach((s) => (lx -= 25 + g.measureText(s.label).width));
        lx = Math.max(lx + 10, M.l + g.measureText(opt.title).width + 14);
        g.textBaseline = "top";
        opt.series.forEach((s) => {
          g.fillStyle = s.color;
          g.fillRect(lx, 8, 12, 3);
          g.fillStyle = "#d8dde5";
          g.fillText(s.label, lx + 15, 3);
          lx += 15 + g.measureText(s.label).width + 10;
        });
      } else {
        /* heat map: a row per item, per pixel column the largest value */
        const rows = opt.rows;
        const rh = ph / rows.length;
        const img = g.createImageData(Math.max(1, Math.round(pw * dpr)), Math.max(1, Math.round(ph * dpr)));
        const iw = img.width;
        const ih = img.height;
        const colMax = new Float32Array(iw);
        rows.forEach((r, ri) => {
          colMax.fill(-1);
          for (let i = 0; i < N; ++i) {
            const c = Math.min(iw - 1, Math.max(0, Math.floor(((T[i] - T0) / (T1 - T0 || 1)) * iw)));
            if (r.data[i] > colMax[c]) colMax[c] = r.data[i];
          }
          for (let c = 1; c < iw; ++c) if (colMax[c] < 0) colMax[c] = colMax[c - 1];
          const y0 = Math.round((ri * ih) / rows.length);
          const y1 = Math.round(((ri + 1) * ih) / rows.length);
          for (let c = 0; c < iw; ++c) {
            const col = lerp3(HEAT_STOPS, Math.max(0, colMax[c]) / (opt.vmax || 1));
            for (let y = y0; y < y1; ++y) {
              const o = 4 * (y * iw + c);
              img.data[o] = col[0] * 255;
              img.data[o + 1] = col[1] * 255;
              img.data[o + 2] = col[2] * 255;
              img.data[o + 3] = 255;
            }
          }
        });
        g.putImageData(img, Math.round(M.l * dpr), Math.round(M.t * dpr));
        g.setTransform(dpr, 0, 0, dpr, 0, 0);
        g.textAlign = "right";
        g.textBaseline = "middle";
        g.fillStyle = "#aab3c0";
        g.font = "9px system-ui, sans-serif";
        const every = rh >= 8.5 ? 1 : Math.ceil(9 / rh);
        rows.forEach((r, ri) => {
          if (ri % every === 0) g.fillText(r.label, M.l - 4, M.t + (ri + 0.5) * rh);
        });
        /* colour scale */
        g.font = "11px system-ui, sans-serif";
        g.textBaseline = "top";
        const lw = g.measureText(opt.vmaxLabel).width;
        const sx = w - M.r - lw - 4 - 70;
        const grad = g.createLinearGradient(sx, 0, sx + 70, 0);
        HEAT_STOPS.forEach((s, i) => grad.addColorStop(i / (HEAT_STOPS.length - 1), css(s)));
        g.fillStyle = grad;
        g.fillRect(sx, 6, 70, 7);
        g.fillStyle = "#8a94a3";
        g.textAlign = "right";
        g.fillText("0", sx - 3, 3);
        g.textAlign = "left";
        g.fillText(opt.vmaxLabel, sx + 74, 3);
      }
      self.img = g.getImageData(0, 0, cv.width, cv.height);
      self.w = w;
      self.h = h;
      self.cursor(self.f);
    };
    self.cursor = function (f) {
      self.f = f;
      if (!self.img) return;
      const g = cv.getContext("2d");
      g.setTransform(1, 0, 0, 1, 0, 0);
      g.putImageData(self.img, 0, 0);
      const dpr = window.devicePixelRatio || 1;
      g.setTransform(dpr, 0, 0, dpr, 0, 0);
      const x = Math.round(xOf(T[f], self.w)) + 0.5;
      g.strokeStyle = "#ffffff";
      g.lineWidth = 1;
      g.beginPath();
      g.moveTo(x, M.t);
      g.lineTo(x, self.h - M.b);
      g.stroke();
      if (opt.kind === "lines" && !opt.empty) {
        const ph = self.h - M.t - M.b;
        opt.series.forEach((s) => {
          const y = M.t + ph - ((s.data[f] - self.lo) / (self.hi - self.lo)) * ph;
          g.fillStyle = s.color;
          g.beginPath();
          g.arc(x, y, 3, 0, 2 * Math.PI);
          g.fill();
        });
      }
    };
    function seekAt(e) {
      const r = cv.getBoundingClientRect();
      const t = tOf(e.clientX - r.left, r.width);
      pause();
      showFrame(frameAt(Math.max(T0, Math.min(T1, t))));
    }
    cv.addEventListener("pointerdown", (e) => {
      cv.setPointerCapture(e.pointerId);
      seekAt(e);
    });
    cv.addEventListener("pointermove", (e) => {
      if (e.buttons & 1) seekAt(e);
    });
    plots.push(self);
    return self;
  }

  function disp(src) {
    const out = new Float64Array(N);
    for (let i = 0; i < N; ++i) out[i] = norm3(src, 3 * i, src, 0);
    return out;
  }
  const opening = D.opening_mm || disp(D.points.incisal);
  const condL = disp(D.points.condyle_left);
  const condR = disp(D.points.condyle_right);
  Plot({
    kind: "lines",
    title: "displacement (mm)",
    series: [
      { label: D.opening_mm ? "opening" : "incisal", color: "#ffd54a", data: opening },
      { label: "condyle L", color: "#4dd0e1", data: condL },
      { label: "condyle R", color: "#f06292", data: condR },
    ],
  });
  const F = D.forces;
  Plot({
    kind: "lines",
    title: "contact force (N)",
    empty: F ? null : "no contacts.csv in the result directory",
    series: F
      ? [
          { label: "TMJ L", color: "#4dd0e1", data: F.tmj_left_N },
          { label: "TMJ R", color: "#f06292", data: F.tmj_right_N },
          { label: "occlusal", color: "#ffb74d", data: F.occlusal_N },
        ]
      : [],
  });
  let regionMax = 0;
  D.regions.forEach((r) => {
    if (r.force_N) for (let i = 0; i < N; ++i) regionMax = Math.max(regionMax, r.force_N[i]);
  });
  Plot({
    kind: "heat",
    title: "force per tooth (N)",
    weight: 1.25,
    empty: !D.regions.length ? "the model has no contact regions (teeth)" : F ? null : "no contacts.csv in the result directory",
    rows: D.regions.map((r) => ({ label: r.name, data: r.force_N || new Float64Array(N) })),
    vmax: regionMax || 1,
    vmaxLabel: fmt(regionMax, 0) + " N",
  });
  Plot({
    kind: "heat",
    title: "muscle activation",
    weight: 1.45,
    empty: !D.muscles.length ? "the model has no muscles" : D.has_muscles ? null : "no muscles.csv in the result directory",
    rows: D.muscles.map((m) => ({ label: muscleLabel(m.name), data: m.activation || new Float64Array(N) })),
    vmax: 1,
    vmaxLabel: "1",
  });

  /* ---- panels: layers, readout, legend, header ---- */

  const layersBox = document.getElementById("layers");
  layersBox.innerHTML = "<details><summary>layers</summary><div></div></details>";
  const layers = layersBox.querySelector("div");
  function addSwitch(parent, label, obj, color) {
    const l = document.createElement("label");
    const cb = document.createElement("input");
    cb.type = "checkbox";
    cb.checked = obj.visible;
    cb.addEventListener("change", () => {
      obj.visible = cb.checked;
      requestRender();
    });
    l.appendChild(cb);
    if (color !== undefined) {
      const sw = document.createElement("span");
      sw.className = "swatch";
      sw.style.background = "#" + new THREE.Color(color).getHexString();
      l.appendChild(sw);
    }
    l.appendChild(document.createTextNode(label));
    parent.appendChild(l);
  }
  D.bodies.forEach((b, bi) => {
    const own = D.meshes.map((m, i) => i).filter((i) => D.meshes[i].body === bi);
    if (!own.length) return;
    const h = document.createElement("div");
    h.className = "head";
    h.textContent = b.name + (b.slot >= 0 ? " (moving)" : "");
    layers.appendChild(h);
    own.forEach((i) => {
      const m = D.meshes[i];
      const lab = m.name + (m.triangles < m.source_triangles ? " (" + m.triangles + " of " + m.source_triangles + " tri.)" : "");
      addSwitch(layers, lab, meshObjects[i], (KIND[m.kind] || KIND.bone).color);
    });
  });
  const h2 = document.createElement("div");
  h2.className = "head";
  h2.textContent = "layers";
  layers.appendChild(h2);
  addSwitch(layers, "muscles (" + muscles.reduce((n, m) => n + m.segs.length, 0) + " fibre segments)", muscleLayer);
  addSwitch(layers, C ? "contact points" : "contact points (none: run with --points)", contactLayer);
  addSwitch(layers, "trails", trailLayer);

  const readout = document.getElementById("readout");
  function row(label, value) {
    return "<tr><td>" + label + "</td><td class=v>" + value + "</td></tr>";
  }
  function esc(s) {
    return String(s).replace(/[&<>"]/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;" })[c]);
  }
  function updateReadout(f) {
    let h = "<table>";
    h += row("time", T[f].toFixed(3) + " s");
    h += row(D.opening_mm ? "opening" : "incisal displacement", fmt(opening[f], 2) + " mm");
    h += row("condyle L / R", fmt(condL[f], 2) + " / " + fmt(condR[f], 2) + " mm");
    if (F) {
      h += row("TMJ force L / R", fmt(F.tmj_left_N[f], 1) + " / " + fmt(F.tmj_right_N[f], 1) + " N");
      h += row("occlusal force", fmt(F.occlusal_N[f], 1) + " N");
    }
    if (C) h += row("contact points", String(contactsShown) + (C.stride > 1 ? " (step " + (f - (f % C.stride)) + ")" : ""));
    if (D.has_muscles) {
      const top = D.muscles
        .map((m) => ({ n: m.name, a: m.activation[f], F: m.force_N[f] }))
        .sort((a, b) => b.a - a.a)
        .slice(0, 4);
      h += '<tr class=head><td colspan=2>most active muscles</td></tr>';
      top.forEach((m) => {
        h += row(esc(muscleLabel(m.n)), fmt(m.a, 2) + "  " + fmt(m.F, 0) + " N");
      });
    }
    readout.innerHTML = h + "</table>";
  }

  const legend = document.getElementById("legend");
  (function () {
    let h = "";
    h += '<div class=row><span>activation 0</span><span class=bar style="background:' + gradientCss(ACT_STOPS) + '"></span><span>1</span></div>';
    if (C)
      h +=
        '<div class=row><span>contact 0</span><span class=bar style="background:' +
        gradientCss(FORCE_STOPS) +
        '"></span><span>' +
        fmt(C.max_force_N, 1) +
        " N / point</span></div>";
    h += '<div class=row>' + TRAILS.map((t) => '<span class=dot style="background:#' + new THREE.Color(t.color).getHexString() + '"></span>' + t.label).join(" ") + "</div>";
    legend.innerHTML = h;
  })();

  const meta = document.getElementById("meta");
  meta.textContent =
    (D.model ? D.model + "  |  " : "") +
    D.run_dir +
    "  |  " +
    N +
    " frames, " +
    (T1 - T0).toFixed(3) +
    " s" +
    (C ? "  |  " + C.kept + " contact points" + (C.stride > 1 ? " (every " + C.stride + "th step of " + C.read + ")" : "") : "");

  /* ---- time controls ---- */

  const slider = document.getElementById("slider");
  const timeLabel = document.getElementById("time");
  const playBtn = document.getElementById("play");
  const speedSel = document.getElementById("speed");
  const loopBox = document.getElementById("loop");
  slider.max = String(N - 1);
  let playing = false;
  let speed = 1;
  let simT = T0;
  let lastTs = null;
  function tick() {
    if (!playing) return;
    const ts = performance.now();
    if (lastTs !== null) {
      simT += ((ts - lastTs) / 1000) * speed;
      if (simT > T1) {
        if (loopBox.checked && T1 > T0) simT = T0 + ((simT - T0) % (T1 - T0));
        else {
          simT = T1;
          pause();
        }
      }
      showFrame(frameAt(simT));
    }
    lastTs = ts;
    if (playing) requestAnimationFrame(tick);
  }
  function play() {
    if (playing) return;
    if (cur >= N - 1) showFrame(0);
    playing = true;
    simT = T[Math.max(0, cur)];
    lastTs = null;
    playBtn.innerHTML = "&#10074;&#10074;";
    requestAnimationFrame(tick);
  }
  function pause() {
    playing = false;
    playBtn.innerHTML = "&#9654;";
  }
  playBtn.addEventListener("click", () => (playing ? pause() : play()));
  speedSel.addEventListener("change", () => {
    speed = parseFloat(speedSel.value) || 1;
  });
  slider.addEventListener("input", () => {
    pause();
    showFrame(parseInt(slider.value, 10));
  });
  document.querySelectorAll("#bar [data-view]").forEach((b) => b.addEventListener("click", () => setView(b.dataset.view)));
  window.addEventListener("keydown", (e) => {
    if (e.target && (e.target.tagName === "INPUT" || e.target.tagName === "SELECT") && e.key !== " ") return;
    const step = e.shiftKey ? 10 : 1;
    if (e.key === " ") {
      e.preventDefault();
      playing ? pause() : play();
    } else if (e.key === "ArrowRight") {
      pause();
      showFrame(cur + step);
    } else if (e.key === "ArrowLeft") {
      pause();
      showFrame(cur - step);
    } else if (e.key === "Home") {
      pause();
      showFrame(0);
    } else if (e.key === "End") {
      pause();
      showFrame(N - 1);
    }
  });
  window.addEventListener("resize", () => {
    resize();
    plots.forEach((p) => p.draw());
    requestRender();
  });

  /* ---- the API ---- */

  V.seek = function (t) {
    pause();
    showFrame(frameAt(+t));
    renderNow();
    return cur;
  };
  V.mandibleMatrix = function () {
    mandibleGroup.updateMatrixWorld(true);
    return Array.prototype.slice.call(mandibleGroup.matrixWorld.elements);
  };
  V.play = play;
  V.pause = pause;
  V.setSpeed = function (x) {
    speed = +x;
    speedSel.value = String(x);
  };
  V.setView = setView;

  /* ---- start ---- */

  resize();
  plots.forEach((p) => p.draw());
  setView(VIEWS[HASH.view] ? HASH.view : "oblique");
  showFrame(HASH.seek !== undefined ? frameAt(parseFloat(HASH.seek)) : 0);
  renderNow();
  V.buildMs = Math.round(performance.now());
  V.ready = true;

  if (HASH.test !== undefined) {
    const report = { ready: V.ready, webgl: webgl, frameCount: N, buildMs: V.buildMs, background: BG, seeks: [] };
    HASH.test.split(",").forEach((s) => {
      const t = parseFloat(s);
      V.seek(t);
      const px = { count: 0, hash: 0, w: 0, h: 0 };
      if (renderer) {
        const gl = renderer.getContext();
        const w = gl.drawingBufferWidth;
        const h = gl.drawingBufferHeight;
        const buf = new Uint8Array(4 * w * h);
        gl.readPixels(0, 0, w, h, gl.RGBA, gl.UNSIGNED_BYTE, buf);
        let hash = 0x811c9dc5;
        let count = 0;
        for (let i = 0; i < buf.length; i += 4) {
          if (Math.abs(buf[i] - BG[0]) + Math.abs(buf[i + 1] - BG[1]) + Math.abs(buf[i + 2] - BG[2]) > 12) ++count;
          for (let k = 0; k < 4; ++k) hash = Math.imul(hash ^ buf[i + k], 16777619) >>> 0;
        }
        px.count = count;
        px.hash = hash;
        px.w = w;
        px.h = h;
      }
      report.seeks.push({
        t: t,
        frame: cur,
        time_s: T[cur],
        matrix: V.mandibleMatrix(),
        width: px.w,
        height: px.h,
        nonBackground: px.count,
        fraction: px.w ? px.count / (px.w * px.h) : 0,
        checksum: ("0000000" + px.hash.toString(16)).slice(-8),
        contacts: contactsShown,
      });
    });
    report.errors = V.errors.slice();
    const pre = document.getElementById("jawsim-test-report");
    pre.textContent = JSON.stringify(report);
  }
})();
