// Renders the exported stabnoise GLSL over an exported 2D table (or a slice of a 3D one) in WebGL2, then
// reads the pixels back into #pixels (base64 of the red channel, row 0 at the top) so that a headless
// browser can be checked against `stabnoise render`. Written with index.html by
// `stabnoise export TABLE --format web -o DIR`.

const status = document.getElementById("status");

function pair(text, name) {
  const parts = text.split(/[x,]/).map(Number);
  const values = parts.length === 1 ? [parts[0], parts[0]] : parts;
  if (values.length !== 2 || !values.every(Number.isFinite)) {
    throw new Error(`${name} must be one number or two separated by 'x' or ','; got '${text}'`);
  }
  return values;
}

async function fetchOk(url, kind) {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`cannot load ${kind} ${url}: HTTP ${response.status}`);
  return response;
}

function littleEndianFloats(buffer) {
  const littleHost = new Uint8Array(new Uint32Array([1]).buffer)[0] === 1;
  if (littleHost) return new Float32Array(buffer);
  const view = new DataView(buffer);
  return Float32Array.from({ length: buffer.byteLength / 4 }, (_, i) => view.getFloat32(4 * i, true));
}

function compile(gl, type, source) {
  const shader = gl.createShader(type);
  gl.shaderSource(shader, source);
  gl.compileShader(shader);
  if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) {
    throw new Error(`shader does not compile: ${gl.getShaderInfoLog(shader)}`);
  }
  return shader;
}

async function main() {
  const query = new URLSearchParams(location.search);
  const shaderUrl = query.get("shader") || "stabnoise.glsl";
  // ROWSxCOLUMNS, axis 0 first, as `stabnoise render --size`
  const [height, width] = pair(query.get("size") || "256x256", "size");
  const spacing = pair(query.get("spacing") || "0.125", "spacing");
  const offset = pair(query.get("offset") || "0,0", "offset");
  const mode = query.get("mode") || "noise";
  const depth = Number(query.get("z") || "0");  // the third coordinate, for 3D tables
  if (!Number.isFinite(depth)) throw new Error(`z must be a number; got '${query.get("z")}'`);
  // the combinators of the snippet's own section (ridged ... warp), each with its defaults
  const combinators = ["ridged", "billow", "hybrid", "pingpong", "warp"];
  const modes = ["noise", "fbm", "gradient", ...combinators, "cellular"];
  if (!modes.includes(mode)) throw new Error(`mode must be one of ${modes.join(", ")}; got '${mode}'`);
  // the values mapped to black and white for a combinator (its .range in the library, as `stabnoise render`)
  const range = query.get("range") ? pair(query.get("range"), "range") : null;
  const axis = Number(query.get("axis") || "0");  // the gradient component shown, for mode=gradient

  const glsl = await (await fetchOk(shaderUrl, "shader")).text();
  const sidecarUrl = `${shaderUrl}.json`;  // every export's sidecar is its file name + ".json"
  const sidecar = await (await fetchOk(sidecarUrl, "sidecar")).json();
  const name = sidecar.name || "stabnoise";  // the prefix of the snippet's names (export --name)
  const dims = sidecar.shape.length;
  if (dims !== 2 && dims !== 3) throw new Error(`this page shows 2D tables (and slices of 3D ones); got shape ${sidecar.shape}`);
  if (!(Number.isInteger(axis) && axis >= 0 && axis < dims)) throw new Error(`axis must be 0 to ${dims - 1}; got '${query.get("axis")}'`);
  const textureUrl = new URL(sidecar.files.texture, new URL(sidecarUrl, location.href)).href;
  const values = littleEndianFloats(await (await fetchOk(textureUrl, "texture")).arrayBuffer());
  const count = sidecar.shape.reduce((a, b) => a * b, 1);
  if (values.length !== count) throw new Error(`texture has ${values.length} values, expected ${count}`);

  const canvas = document.getElementById("canvas");
  canvas.width = width;
  canvas.height = height;
  const gl = canvas.getContext("webgl2", { antialias: false, preserveDrawingBuffer: true, premultipliedAlpha: false });
  if (!gl) throw new Error("WebGL2 is not available in this browser");

  const target = dims === 3 ? gl.TEXTURE_3D : gl.TEXTURE_2D;
  gl.bindTexture(target, gl.createTexture());
  // the last table axis runs along the width: texel (x, y[, z]) = table[(z,) y, x]
  const [n0, n1, n2] = sidecar.shape;
  if (dims === 3) gl.texImage3D(target, 0, gl.R32F, n2, n1, n0, 0, gl.RED, gl.FLOAT, values);
  else gl.texImage2D(target, 0, gl.R32F, n1, n0, 0, gl.RED, gl.FLOAT, values);
  // R32F cannot be filtered; without NEAREST and no mipmaps the texture would be incomplete
  gl.texParameteri(target, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
  gl.texParameteri(target, gl.TEXTURE_MAG_FILTER, gl.NEAREST);

  const vertex = "#version 300 es\nin vec2 corner;\nvoid main() { gl_Position = vec4(corner, 0.0, 1.0); }\n";
  const [lo, hi] = sidecar.bounds;
  const fragment = `#version 300 es
${glsl}
uniform vec2 spacing;
uniform vec2 offset;
uniform float height;
uniform float depth;
uniform float lo;
uniform float hi;
uniform int fbm;
uniform int axis;
out vec4 color;
void main() {
    // canvas y grows upwards; image row 0 is the top row
    vec2 sample_index = vec2(height - 1.0 - floor(gl_FragCoord.y), floor(gl_FragCoord.x));
    ${dims === 3 ? "vec3 p = vec3(offset + sample_index * spacing, depth);" : "vec2 p = offset + sample_index * spacing;"}
    float value = fbm == 1 ? ${name}_fbm(p) : fbm == 2 ? ${name}_gradient(p)[axis]
        : fbm == 3 ? ${name}_ridged(p) : fbm == 4 ? ${name}_billow(p) : fbm == 5 ? ${name}_hybrid(p)
        : fbm == 6 ? ${name}_pingpong(p) : fbm == 7 ? ${name}_warp(p)
        : fbm == 8 ? ${name}_cellular(p, 0, 0, 1.0) : ${name}(p);  // 8: cellular F1, euclidean, jitter 1
    color = vec4(vec3((value - lo) / (hi - lo)), 1.0);
}
`;
  const program = gl.createProgram();
  gl.attachShader(program, compile(gl, gl.VERTEX_SHADER, vertex));
  gl.attachShader(program, compile(gl, gl.FRAGMENT_SHADER, fragment));
  gl.linkProgram(program);
  if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error(`link failed: ${gl.getProgramInfoLog(program)}`);
  gl.useProgram(program);

  // the fBm range is the table's bounds times the sum of the octave amplitudes (also the default span of
  // the multifractals, whose own ranges range= gives exactly)
  let amplitude = 1.0;
  if (mode === "fbm" || (combinators.includes(mode) && mode !== "warp")) {
    const octaves = Number(glsl.match(/_FBM_OCTAVES (\d+)/)[1]);
    const gain = Number(glsl.match(/_FBM_GAIN ([-\d.e]+)/)[1]);
    amplitude = 0;
    for (let b = 0; b < octaves; ++b) amplitude += gain ** b;
  }
  gl.uniform2f(gl.getUniformLocation(program, "spacing"), spacing[0], spacing[1]);
  gl.uniform2f(gl.getUniformLocation(program, "offset"), offset[0], offset[1]);
  gl.uniform1f(gl.getUniformLocation(program, "height"), height);
  gl.uniform1f(gl.getUniformLocation(program, "depth"), depth);
  // a gradient component lies within ±(hi - lo): the spline's weight derivatives sum to 0 along one
  // axis, their positive part to at most 1, and the other axes' weights to 1
  // cellular F1 (euclidean, jitter 1) lies within [0, sqrt(d)]: its proved bound (stabnoise.noise.cellular)
  const [shownLo, shownHi] = range || (mode === "gradient" ? [lo - hi, hi - lo]
    : mode === "cellular" ? [0, Math.sqrt(dims)] : [lo * amplitude, hi * amplitude]);
  gl.uniform1f(gl.getUniformLocation(program, "lo"), shownLo);
  gl.uniform1f(gl.getUniformLocation(program, "hi"), shownHi);
  gl.uniform1i(gl.getUniformLocation(program, "fbm"), modes.indexOf(mode));
  gl.uniform1i(gl.getUniformLocation(program, "axis"), axis);
  gl.uniform1i(gl.getUniformLocation(program, `${name}_table`), 0);

  const corners = gl.createBuffer();
  gl.bindBuffer(gl.ARRAY_BUFFER, corners);
  gl.bufferData(gl.ARRAY_BUFFER, new Float32Array([-1, -1, 1, -1, -1, 1, 1, 1]), gl.STATIC_DRAW);
  const location_ = gl.getAttribLocation(program, "corner");
  gl.enableVertexAttribArray(location_);
  gl.vertexAttribPointer(location_, 2, gl.FLOAT, false, 0, 0);
  gl.viewport(0, 0, width, height);
  gl.drawArrays(gl.TRIANGLE_STRIP, 0, 4);

  const rgba = new Uint8Array(width * height * 4);
  gl.readPixels(0, 0, width, height, gl.RGBA, gl.UNSIGNED_BYTE, rgba);
  const gray = new Uint8Array(width * height);
  for (let y = 0; y < height; ++y) {
    const row = height - 1 - y;  // readPixels starts at the bottom row
    for (let x = 0; x < width; ++x) gray[row * width + x] = rgba[4 * (y * width + x)];
  }
  let binary = "";
  for (let i = 0; i < gray.length; ++i) binary += String.fromCharCode(gray[i]);
  const pixels = document.getElementById("pixels");
  pixels.dataset.width = String(width);
  pixels.dataset.height = String(height);
  pixels.textContent = btoa(binary);
  status.textContent = `done: ${height}x${width} ${mode}, table ${sidecar.shape.join("x")}, renderer ${gl.getParameter(gl.RENDERER)}`;
}

main().catch((error) => { status.textContent = `error: ${error.message}`; });
