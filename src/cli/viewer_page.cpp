#include "cli/viewer_page.h"

#include <utility>

namespace penumbra::cli {
namespace {

// The page. Shading matches image.png: radiance B/π × 2^exposure, clamped, sRGB-encoded per fragment
// from the interpolated vertex radiosity (the GLB's _RADIOSITY); illuminance is 179 lm/W × the
// luminance-weighted _IRRADIANCE, on the log scale and ramp of render/photometric.h.
constexpr const char* kPage = R"HTML(<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>Penumbra viewer</title>
<style>
  html, body { margin: 0; height: 100%; overflow: hidden; background: #000; color: #eee; font: 13px sans-serif; }
  canvas#view { display: block; }
  #ui { position: absolute; top: 8px; left: 8px; background: rgba(0, 0, 0, 0.65); padding: 8px 10px; border-radius: 4px; }
  #ui label { display: block; margin: 4px 0; }
  #legend { position: absolute; top: 8px; right: 8px; background: rgba(255, 255, 255, 0.9); color: #000; padding: 6px 8px; border-radius: 4px; }
  #legend .row { display: flex; }
  #legendLabels { position: relative; width: 56px; margin-left: 4px; }
  #legendLabels div { position: absolute; left: 0; transform: translateY(-50%); white-space: nowrap; }
  #help { color: #bbb; max-width: 260px; }
  body.bare #ui, body.bare #legend { display: none; }
</style>
</head>
<body>
<div id="ui">
  <div><b id="title"></b></div>
  <label>camera <select id="camera"></select></label>
  <label>controls <select id="mode"><option value="orbit">orbit</option><option value="walk">walk</option></select></label>
  <label>exposure <input id="exposure" type="range" min="-12" max="12" step="0.1"> <span id="exposureValue"></span> stops</label>
  <label><input id="wireframe" type="checkbox"> mesh wireframe (the leaves' triangles)</label>
  <label>show <select id="display"><option value="radiance">radiance (like image.png)</option>
    <option value="lux">illuminance, lux (false colour)</option></select></label>
  <div id="help">orbit: drag to turn, right-drag to pan, wheel to zoom. walk: W/A/S/D or arrows to move, Q/E down/up, drag to look.</div>
  <div id="status">loading the solution…</div>
</div>
<div id="legend" hidden>
  <div>illuminance (lux)</div>
  <div class="row"><canvas id="legendBar" width="18" height="220"></canvas><div id="legendLabels"></div></div>
</div>
<script>window.PENUMBRA = @CONFIG@;</script>
@DATA@
<script type="module">
// three.js and the solution are embedded (base64) so that the page runs from file:// without a server:
// each module becomes a blob URL, its imports rewritten to the blob URLs of the modules it names.
const bytes = (id) => Uint8Array.from(atob(document.getElementById(id).textContent.trim()), (c) => c.charCodeAt(0));
const source = (id) => new TextDecoder().decode(bytes(id));
const blob = (text) => URL.createObjectURL(new Blob([text], { type: 'text/javascript' }));
const swap = (text, names) => {
  for (const [from, to] of Object.entries(names))
    text = text.split(`'${from}'`).join(`'${to}'`).split(`"${from}"`).join(`"${to}"`);
  return text;
};
const coreUrl = blob(source('three-core'));
const threeUrl = blob(swap(source('three-module'), { './three.core.js': coreUrl }));
const gltfUrl = blob(swap(source('gltf-loader'), {
  three: threeUrl,
  '../utils/BufferGeometryUtils.js': blob(swap(source('buffer-geometry-utils'), { three: threeUrl })),
  '../utils/SkeletonUtils.js': blob(swap(source('skeleton-utils'), { three: threeUrl })),
}));
const orbitUrl = blob(swap(source('orbit-controls'), { three: threeUrl }));
const THREE = await import(threeUrl);
const { GLTFLoader } = await import(gltfUrl);
const { OrbitControls } = await import(orbitUrl);

const cfg = window.PENUMBRA;
const params = new URLSearchParams(location.search);
if (params.get('ui') === '0') document.body.classList.add('bare');
document.title = 'Penumbra viewer: ' + cfg.name;
document.getElementById('title').textContent = cfg.name;
const status = document.getElementById('status');

// The false-colour ramp of render/photometric.h (display sRGB knots, piecewise linear)
const KNOTS = [[0, 0, 0.3], [0, 0.2, 1], [0, 0.9, 1], [0.1, 0.8, 0.1], [1, 0.95, 0], [1, 0.1, 0], [1, 1, 1]];
function ramp(t) {
  t = Math.min(1, Math.max(0, t)) * 6;
  const i = Math.min(5, Math.floor(t)), f = t - i;
  return KNOTS[i].map((a, k) => a + f * (KNOTS[i + 1][k] - a));
}

const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
renderer.setPixelRatio(1);
renderer.setSize(window.innerWidth, window.innerHeight);
renderer.outputColorSpace = THREE.LinearSRGBColorSpace;  // the shader encodes sRGB itself, as image.png
renderer.domElement.id = 'view';
document.body.appendChild(renderer.domElement);
const scene = new THREE.Scene();
const camera = new THREE.PerspectiveCamera(45, window.innerWidth / window.innerHeight, 1e-3, 1e4);
const controls = new OrbitControls(camera, renderer.domElement);
// Frames are drawn when something changed (the camera, a control, the window), not continuously
let dirty = true;
const redraw = () => { dirty = true; };
controls.addEventListener('change', redraw);

const uniforms = {
  scale: { value: Math.pow(2, cfg.exposure) },
  mode: { value: 0 },
  lo: { value: 1 }, hi: { value: 1000 },
  efficacy: { value: cfg.efficacy },
};
const material = new THREE.ShaderMaterial({
  uniforms,
  side: THREE.DoubleSide,
  vertexShader: `
    attribute vec3 radiosity;
    attribute vec3 irradiance;
    attribute float oneSided;
    varying vec3 vB;
    varying vec3 vE;
    varying float vOneSided;
    void main() {
      vB = radiosity;
      vE = irradiance;
      vOneSided = oneSided;
      gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
    }`,
  fragmentShader: `
    uniform float scale;
    uniform int mode;
    uniform float lo;
    uniform float hi;
    uniform float efficacy;
    varying vec3 vB;
    varying vec3 vE;
    varying float vOneSided;
    vec3 srgb(vec3 v) {
      v = clamp(v, 0.0, 1.0);
      return mix(12.92 * v, 1.055 * pow(v, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), v));
    }
    vec3 ramp(float t) {
      vec3 k[7];
      k[0] = vec3(0.0, 0.0, 0.3); k[1] = vec3(0.0, 0.2, 1.0); k[2] = vec3(0.0, 0.9, 1.0); k[3] = vec3(0.1, 0.8, 0.1);
      k[4] = vec3(1.0, 0.95, 0.0); k[5] = vec3(1.0, 0.1, 0.0); k[6] = vec3(1.0, 1.0, 1.0);
      float x = clamp(t, 0.0, 1.0) * 6.0;
      int i = int(min(5.0, floor(x)));
      vec3 a = k[0], b = k[1];
      for (int j = 0; j < 6; ++j) if (j == i) { a = k[j]; b = k[j + 1]; }
      return mix(a, b, x - float(i));
    }
    void main() {
      // Back faces as image.png draws them: one-sided ones black and opaque (a wall seen from behind hides
      // what lies beyond it), two-sided ones not at all (their coincident twin shows that side)
      if (!gl_FrontFacing) {
        if (vOneSided < 0.5) discard;
        gl_FragColor = vec4(0.0, 0.0, 0.0, 1.0);
        return;
      }
      if (mode == 0) {
        gl_FragColor = vec4(srgb(vB / 3.14159265358979 * scale), 1.0);
      } else {
        float lux = efficacy * dot(vE, vec3(0.2126, 0.7152, 0.0722));
        float t = lux <= lo ? 0.0 : min(1.0, log(lux / lo) / log(hi / lo));
        gl_FragColor = vec4(ramp(t), 1.0);
      }
    }`,
});
const wireMaterial = new THREE.MeshBasicMaterial({ color: 0xff3030, wireframe: true,  // pulled in front
  polygonOffset: true, polygonOffsetFactor: -1, polygonOffsetUnits: -1 });
let wire = null;

// Cameras: the scene's, else one framing the solution
const cameraSelect = document.getElementById('camera');
let sceneSize = 1;
function useCamera(k) {
  const c = cfg.cameras[k];
  if (!c) return;
  camera.fov = c.fov_y_deg;
  camera.up.set(...c.up);
  camera.position.set(...c.position);
  controls.target.set(...c.look_at);
  camera.lookAt(controls.target);
  camera.updateProjectionMatrix();
  controls.update();
  if (mode.value === 'walk') toWalk();
}

// Walk: the orbit target kept just in front of the eye, both moved by the keys
const mode = document.getElementById('mode');
const keys = new Set();
function toWalk() {
  const dir = new THREE.Vector3().subVectors(controls.target, camera.position).normalize();
  controls.target.copy(camera.position).addScaledVector(dir, 0.01 * sceneSize);
  controls.enableZoom = false;
  controls.update();
}
mode.addEventListener('change', () => {
  if (mode.value === 'walk') { toWalk(); } else {
    const dir = new THREE.Vector3().subVectors(controls.target, camera.position).normalize();
    controls.target.copy(camera.position).addScaledVector(dir, 0.3 * sceneSize);
    controls.enableZoom = true;
    controls.update();
  }
});
window.addEventListener('keydown', (e) => keys.add(e.key.toLowerCase()));
window.addEventListener('keyup', (e) => keys.delete(e.key.toLowerCase()));
/// The direction the pressed keys ask for: forward on the plane normal to the camera's up, right, up.
function walkDirection(pressed) {
  const up = camera.up.clone().normalize();
  const forward = new THREE.Vector3().subVectors(controls.target, camera.position);
  forward.addScaledVector(up, -forward.dot(up)).normalize();
  const right = new THREE.Vector3().crossVectors(forward, up).normalize();
  const step = new THREE.Vector3();
  if (pressed.has('w') || pressed.has('arrowup')) step.add(forward);
  if (pressed.has('s') || pressed.has('arrowdown')) step.sub(forward);
  if (pressed.has('d') || pressed.has('arrowright')) step.add(right);
  if (pressed.has('a') || pressed.has('arrowleft')) step.sub(right);
  if (pressed.has('e')) step.add(up);
  if (pressed.has('q')) step.sub(up);
  return step.lengthSq() > 0 ? step.normalize() : step;
}
function move(step) {
  camera.position.add(step);
  controls.target.add(step);
  controls.update();
  redraw();
}
function walk(dt) {
  if (mode.value !== 'walk' || keys.size === 0) return;
  move(walkDirection(keys).multiplyScalar(0.25 * sceneSize * dt));  // a quarter of the scene per second
}

// Exposure, wireframe, display
const exposure = document.getElementById('exposure');
const exposureValue = document.getElementById('exposureValue');
exposure.value = cfg.exposure;
exposureValue.textContent = Number(cfg.exposure).toFixed(1);
exposure.addEventListener('input', () => {
  uniforms.scale.value = Math.pow(2, Number(exposure.value));
  redraw();
  exposureValue.textContent = Number(exposure.value).toFixed(1);
});
document.getElementById('wireframe').addEventListener('change', (e) => { if (wire) wire.visible = e.target.checked; redraw(); });
const display = document.getElementById('display');
function setDisplay() {
  uniforms.mode.value = display.value === 'lux' ? 1 : 0;
  document.getElementById('legend').hidden = display.value !== 'lux';
  redraw();
}
display.addEventListener('change', setDisplay);
if (params.get('display') === 'lux') display.value = 'lux';
if (params.get('wireframe') === '1') document.getElementById('wireframe').checked = true;

// The legend of the lux scale: a decade per label
function drawLegend(lo, hi) {
  const bar = document.getElementById('legendBar'), g = bar.getContext('2d');
  for (let y = 0; y < bar.height; ++y) {
    const c = ramp(1 - y / (bar.height - 1)).map((v) => Math.round(255 * v));
    g.fillStyle = `rgb(${c[0]},${c[1]},${c[2]})`;
    g.fillRect(0, y, bar.width, 1);
  }
  const labels = document.getElementById('legendLabels');
  labels.style.height = bar.height + 'px';
  labels.innerHTML = '';
  const decades = Math.round(Math.log10(hi / lo));
  for (let d = 0; d <= decades; ++d) {
    const div = document.createElement('div');
    div.style.top = (bar.height * (1 - d / decades)) + 'px';
    const v = lo * Math.pow(10, d);
    div.textContent = (d === decades ? '≥' : '') + (v >= 0.01 && v < 1e6 ? String(Number(v.toPrecision(1))) : v.toExponential(0));
    labels.appendChild(div);
  }
}

new GLTFLoader().parse(bytes('solution-glb').buffer, '', (gltf) => {
  let mesh = null;
  gltf.scene.traverse((o) => { if (o.isMesh && !mesh) mesh = o; });
  if (!mesh) { status.textContent = 'the file holds no mesh'; return; }
  const geometry = mesh.geometry;
  geometry.setAttribute('radiosity', geometry.getAttribute('_radiosity'));
  geometry.setAttribute('irradiance', geometry.getAttribute('_irradiance'));
  const oneSided = geometry.getAttribute('_one_sided');  // solution.glb files before it: all one-sided
  geometry.setAttribute('oneSided', oneSided || new THREE.Float32BufferAttribute(new Float32Array(geometry.getAttribute('position').count).fill(1), 1));
  scene.add(new THREE.Mesh(geometry, material));
  wire = new THREE.Mesh(geometry, wireMaterial);
  wire.visible = document.getElementById('wireframe').checked;
  scene.add(wire);
  geometry.computeBoundingBox();
  sceneSize = geometry.boundingBox.getSize(new THREE.Vector3()).length();
  // Lux scale: three decades below the decade above the 90th percentile of the vertices
  const e = geometry.getAttribute('irradiance'), lux = [];
  for (let i = 0; i < e.count; ++i) {
    const v = cfg.efficacy * (0.2126 * e.getX(i) + 0.7152 * e.getY(i) + 0.0722 * e.getZ(i));
    if (v > 0) lux.push(v);
  }
  lux.sort((a, b) => a - b);
  const p90 = lux.length ? lux[Math.min(lux.length - 1, Math.floor(0.9 * lux.length))] : 1;
  uniforms.hi.value = Math.pow(10, Math.ceil(Math.log10(p90)));
  uniforms.lo.value = uniforms.hi.value / 1000;
  drawLegend(uniforms.lo.value, uniforms.hi.value);
  if (cfg.cameras.length === 0) {
    const c = geometry.boundingBox.getCenter(new THREE.Vector3());
    cfg.cameras.push({ name: 'default', fov_y_deg: 45, up: [0, 1, 0], look_at: [c.x, c.y, c.z],
                       position: [c.x, c.y, c.z - 1.3 * sceneSize] });
  }
  cfg.cameras.forEach((c, k) => cameraSelect.add(new Option(c.name, k)));
  cameraSelect.value = Math.min(cfg.cameras.length - 1, Number(params.get('camera') || 0));
  cameraSelect.addEventListener('change', () => useCamera(Number(cameraSelect.value)));
  useCamera(Number(cameraSelect.value));
  // ?walk=D: start in walk mode, D scene units forward of the camera (as holding W would go)
  if (params.get('walk')) {
    mode.value = 'walk';
    toWalk();
    move(walkDirection(new Set(['w'])).multiplyScalar(Number(params.get('walk'))));
  }
  setDisplay();
  // ?exposure=E: as if the slider were moved to E (through its own input handler)
  if (params.get('exposure') !== null) {
    exposure.value = params.get('exposure');
    exposure.dispatchEvent(new Event('input'));
  }
  // ?drag=DX,DY: a left-button mouse drag of DX, DY pixels from the view's centre, as pointer events
  // through OrbitControls' own handlers (the test of the orbit control)
  if (params.get('drag')) {
    const [dx, dy] = params.get('drag').split(',').map(Number);
    const el = renderer.domElement, x = el.clientWidth / 2, y = el.clientHeight / 2;
    const ev = (type, px, py, buttons) => new PointerEvent(type, { pointerId: 1, pointerType: 'mouse', isPrimary: true,
      button: 0, buttons, clientX: px, clientY: py, bubbles: true });
    el.setPointerCapture = () => {};  // a synthetic pointer cannot be captured
    el.releasePointerCapture = () => {};
    el.dispatchEvent(ev('pointerdown', x, y, 1));
    document.dispatchEvent(ev('pointermove', x + dx, y + dy, 1));
    document.dispatchEvent(ev('pointerup', x + dx, y + dy, 0));
  }
  status.textContent = `${geometry.index.count / 3} triangles; illuminance scale ${uniforms.lo.value}–${uniforms.hi.value} lux`;
  redraw();
  document.body.dataset.ready = '1';
}, (err) => { status.textContent = 'cannot read the solution: ' + err; });

window.addEventListener('resize', () => {
  camera.aspect = window.innerWidth / window.innerHeight;
  camera.updateProjectionMatrix();
  renderer.setSize(window.innerWidth, window.innerHeight);
  redraw();
});
let last = performance.now();
renderer.setAnimationLoop((now) => {
  walk(Math.min(0.1, (now - last) / 1000));
  last = now;
  if (!dirty) return;
  dirty = false;
  renderer.render(scene, camera);
});
</script>
</body>
</html>
)HTML";

}  // namespace

std::string base64(const std::string& bytes) {
  static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t a = static_cast<unsigned char>(bytes[i]);
    const uint32_t b = i + 1 < bytes.size() ? static_cast<unsigned char>(bytes[i + 1]) : 0;
    const uint32_t c = i + 2 < bytes.size() ? static_cast<unsigned char>(bytes[i + 2]) : 0;
    const uint32_t v = (a << 16) | (b << 8) | c;
    out += kDigits[(v >> 18) & 63];
    out += kDigits[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? kDigits[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kDigits[v & 63] : '=';
  }
  return out;
}

std::string viewerPage(const std::string& configJson, const std::vector<EmbeddedFile>& files) {
  std::string data;
  for (const EmbeddedFile& f : files)
    data += "<script type=\"text/plain\" id=\"" + f.id + "\">" + base64(f.bytes) + "</script>\n";
  std::string page = kPage;
  for (const auto& [marker, text] : {std::pair<std::string, const std::string*>{"@CONFIG@", &configJson},
                                     std::pair<std::string, const std::string*>{"@DATA@", &data}})
    page.replace(page.find(marker), marker.size(), *text);
  return page;
}

}  // namespace penumbra::cli
