// The live view's page: the MJPEG stream, the fingers' forces polled from /state.json, and how
// many times the picture changed (the browser samples the image into a canvas), which tells the
// viewer (and the headless-browser test) that the picture is live.
#include "scenes/render/live_view.hpp"

namespace graspsim::render {

const std::string& live_view_page() {
  static const std::string page = R"html(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>graspsim live view</title>
<style>
  body { font-family: sans-serif; margin: 16px; background: #f3f4f6; color: #1f2328; }
  main { display: flex; gap: 20px; align-items: flex-start; flex-wrap: wrap; }
  img { border: 1px solid #aab; background: #dde; max-width: 100%; }
  table { border-collapse: collapse; min-width: 300px; }
  th, td { padding: 4px 10px; text-align: right; border-bottom: 1px solid #ccd; }
  th:first-child, td:first-child { text-align: left; }
  .slip { color: #c0201a; font-weight: bold; }
  .stick { color: #188038; }
  .free { color: #777; }
  #status { margin-top: 10px; color: #555; }
</style>
</head>
<body>
<h1>graspsim live view</h1>
<main>
  <img id="frame" src="/stream.mjpg" alt="the newest rendered frame">
  <section>
    <p>simulated time <b id="time">-</b> s, frame <b id="frame-number">-</b></p>
    <table>
      <thead><tr><th>finger</th><th>F<sub>n</sub> (N)</th><th>|F<sub>t</sub>| (N)</th><th>|F| (N)</th><th>contact</th></tr></thead>
      <tbody id="fingers"></tbody>
    </table>
    <p id="status">picture changes seen: <span id="changes">0</span></p>
  </section>
</main>
<script>
"use strict";
const img = document.getElementById("frame");
function cell(text, cls) { const td = document.createElement("td"); td.textContent = text; if (cls) td.className = cls; return td; }
async function poll() {
  try {
    const s = await (await fetch("/state.json", { cache: "no-store" })).json();
    if (s.fingers) {
      document.getElementById("time").textContent = s.t_s.toFixed(3);
      document.getElementById("frame-number").textContent = s.frame;
      const rows = s.fingers.map(f => {
        const tr = document.createElement("tr");
        const state = !f.in_contact ? ["free", "free"] : f.slipping ? ["slipping", "slip"] : ["sticking", "stick"];
        tr.append(cell(f.finger), cell(f.normal_n.toFixed(3)), cell(f.tangential_n.toFixed(3)), cell(f.magnitude_n.toFixed(3)),
                  cell(state[0], state[1]));
        return tr;
      });
      document.getElementById("fingers").replaceChildren(...rows);
    }
  } catch (e) { /* the run ended or has not started: try again */ }
  setTimeout(poll, 100);
}
poll();
// sample the picture into a small canvas and count how often it changes
const canvas = document.createElement("canvas");
canvas.width = 64; canvas.height = 48;
const ctx = canvas.getContext("2d", { willReadFrequently: true });
let last = null, changes = 0;
setInterval(() => {
  if (!img.complete && img.naturalWidth === 0) return;
  if (img.naturalWidth === 0) return;
  ctx.drawImage(img, 0, 0, canvas.width, canvas.height);
  const d = ctx.getImageData(0, 0, canvas.width, canvas.height).data;
  let h = 2166136261;
  for (let i = 0; i < d.length; ++i) h = Math.imul(h ^ d[i], 16777619) >>> 0;
  if (last !== null && h !== last) document.getElementById("changes").textContent = String(++changes);
  last = h;
}, 150);
</script>
</body>
</html>
)html";
  return page;
}

}  // namespace graspsim::render
