// The page sam_viewer serves at /: plain HTML and script, no outside resources. It polls
// /api/state and reloads the pictures when the state's version changes. What matters first is
// at the top: the scene from above and the Q map with its argmax, then the state channels.
#include "viewer/viewer_http.h"

namespace sam::viewer {

const std::string& ViewerPage() {
  static const std::string page = R"PAGE(<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>sam_viewer</title>
<style>
  body { font-family: sans-serif; margin: 12px; background: #1e1e1e; color: #ddd; }
  h1 { font-size: 18px; margin: 0 0 6px 0; }
  #where { font-size: 13px; color: #aaa; margin-bottom: 8px; }
  .row { display: flex; flex-wrap: wrap; gap: 10px; align-items: flex-start; margin-bottom: 10px; }
  figure { margin: 0; }
  figcaption { font-size: 12px; color: #bbb; margin-bottom: 2px; }
  img.channel, #qmap { cursor: crosshair; image-rendering: pixelated; }
  img.picture { border: 1px solid #444; }
  #scene, #camera { max-width: 480px; max-height: 480px; }
  button { font-size: 14px; padding: 3px 10px; }
  input { width: 80px; }
  #error { color: #ff7b7b; min-height: 1.2em; font-size: 14px; }
  table { border-collapse: collapse; font-size: 13px; }
  td { padding: 1px 8px 1px 0; }
  td.value { font-family: monospace; text-align: right; }
  .status { font-size: 14px; }
  .status b { font-family: monospace; }
  .help { font-size: 12px; color: #999; }
</style>
</head>
<body>
<h1>sam_viewer</h1>
<div id="where">connecting...</div>
<div class="row">
  <label>seed <input id="seed" type="number" min="0" placeholder="none"></label>
  <button id="reset">Reset (n)</button>
  <button id="greedy">Greedy step (g)</button>
  <button id="run">Run (r)</button>
  <span class="help" id="help">click a pixel of the state to drive there</span>
</div>
<div class="row status">
  <span>episode <b id="episode">-</b></span>
  <span>step <b id="steps">0</b></span>
  <span>last action <b id="last-action">none</b></span>
  <span>greedy <b id="greedy-action">-</b></span>
  <span id="done"></span>
</div>
<div id="error"></div>
<div class="row" id="overview">
  <figure id="scene-figure" hidden><figcaption>scene from above</figcaption><img id="scene" class="picture" alt="scene"></figure>
  <figure id="qmap-figure" hidden><figcaption>Q map (ring: argmax)</figcaption><img id="qmap" class="picture" alt="Q map"></figure>
  <div>
    <table id="info-table"><tbody id="info"></tbody></table>
    <br>
    <table><tbody id="totals"></tbody></table>
  </div>
  <figure id="camera-figure" hidden><figcaption>camera view</figcaption><img id="camera" class="picture" alt="camera view"></figure>
</div>
<div class="row" id="channels"></div>
<script>
"use strict";
let state = null;
let shownVersion = -1;
let busy = false;

function $(id) { return document.getElementById(id); }

function showError(error) {
  $("error").textContent = error ? (error.code + ": " + error.message + (error.rpc ? " (" + error.rpc + ")" : "")) : "";
}

async function post(path, body) {
  if (busy) return;
  busy = true;
  try {
    const response = await fetch(path, {method: "POST", headers: {"Content-Type": "application/json"},
                                        body: JSON.stringify(body)});
    const answer = await response.json();
    if (answer.error && !answer.spec) showError(answer.error); else render(answer);
  } catch (e) {
    showError({code: "UNAVAILABLE", message: "sam_viewer does not answer: " + e});
  } finally {
    busy = false;
  }
}

function actionText(last) {
  if (!last) return "none";
  if (last.pixel) return last.how + " (" + last.pixel[0] + ", " + last.pixel[1] + ") = action " + last.action;
  return last.how + " action " + last.action;
}

function fillTable(id, rows) {
  $(id).innerHTML = "";
  for (const [name, value] of rows) {
    const tr = document.createElement("tr");
    const a = document.createElement("td"); a.textContent = name;
    const b = document.createElement("td"); b.className = "value"; b.textContent = value;
    tr.append(a, b);
    $(id).append(tr);
  }
}

function number(x, digits) { return typeof x === "number" ? x.toFixed(digits) : String(x); }

function buildChannels(spec) {
  const holder = $("channels");
  holder.innerHTML = "";
  spec.channel_names.forEach((name, k) => {
    const figure = document.createElement("figure");
    const caption = document.createElement("figcaption"); caption.textContent = k + ": " + name;
    const img = document.createElement("img");
    img.className = "channel picture"; img.id = "channel-" + k; img.alt = name; img.dataset.channel = k;
    img.addEventListener("click", clickPixel);
    figure.append(caption, img);
    holder.append(figure);
  });
}

function clickPixel(event) {
  if (!state || state.steering) return;
  const img = event.currentTarget;
  const row = Math.floor(event.offsetY / img.clientHeight * state.spec.height);
  const col = Math.floor(event.offsetX / img.clientWidth * state.spec.width);
  post("/api/step", {pixel: [Math.min(row, state.spec.height - 1), Math.min(col, state.spec.width - 1)]});
}

function render(s) {
  const first = state === null || state.env_id !== s.env_id;
  state = s;
  if (first) buildChannels(s.spec);
  $("where").textContent = "server " + s.server + ", instance " + s.env_id + (s.env_name ? " (" + s.env_name + ")" : "") +
      ", " + s.spec.channels + "x" + s.spec.height + "x" + s.spec.width + ", " + s.spec.num_actions + " " +
      (s.steering ? "steering commands" : "spatial actions") + ", model: " + (s.model || "none");
  $("help").textContent = s.steering ? "arrow keys steer (left, forward, right, back)"
                                     : "click a pixel of the state to drive there";
  $("greedy").disabled = !s.model;
  $("run").disabled = !s.model;
  $("run").textContent = s.running ? "Stop (r)" : "Run (r)";
  $("episode").textContent = s.episode + (s.episode_seed !== null ? " (seed " + s.episode_seed + ")" : "");
  $("steps").textContent = s.totals.steps;
  $("last-action").textContent = actionText(s.last_action);
  $("greedy-action").textContent = s.greedy ? (s.greedy.pixel ? "(" + s.greedy.pixel[0] + ", " + s.greedy.pixel[1] + ")" : "") +
      " action " + s.greedy.action + ", Q " + number(s.greedy.q, 3) : "-";
  $("done").textContent = s.done ? "episode over: reset" : "";
  showError(s.error);
  const info = s.info || {};
  fillTable("info", [["reward", number(info.reward ?? 0, 3)], ["cubes", info.cubes ?? 0],
                     ["distance (m)", number(info.distance_m ?? 0, 3)], ["collision", info.collision ?? false],
                     ["out of play", info.cubes_out_of_play ?? 0], ["inactivity", info.inactivity ?? 0]]);
  fillTable("totals", [["episode reward", number(s.totals.reward, 3)], ["episode cubes", s.totals.cubes],
                       ["episode distance (m)", number(s.totals.distance_m, 3)], ["episode steps", s.totals.steps]]);
  if (s.version === shownVersion) return;
  shownVersion = s.version;
  const v = "?v=" + s.version;
  for (let k = 0; k < s.spec.channels; ++k) $("channel-" + k).src = "/api/channel/" + k + ".png" + v;
  $("qmap-figure").hidden = !(s.model && !s.steering);
  if (s.model && !s.steering && !s.done) $("qmap").src = "/api/qmap.png" + v;
  $("scene-figure").hidden = !s.scene;
  if (s.scene) $("scene").src = "/api/scene.png" + v;
  $("camera-figure").hidden = !s.camera_view;
  if (s.camera_view) $("camera").src = "/api/camera.png" + v;
}

async function poll() {
  try {
    const response = await fetch("/api/state");
    render(await response.json());
  } catch (e) {
    showError({code: "UNAVAILABLE", message: "sam_viewer does not answer: " + e});
  }
}

function resetEpisode() {
  const text = $("seed").value.trim();
  post("/api/reset", {seed: text === "" ? null : Number(text)});
}

$("reset").addEventListener("click", resetEpisode);
$("greedy").addEventListener("click", () => post("/api/step", {greedy: true}));
$("run").addEventListener("click", () => post("/api/run", {on: !(state && state.running)}));
$("qmap").addEventListener("click", clickPixel);
document.addEventListener("keydown", (event) => {
  if (event.target.tagName === "INPUT") return;
  const steer = {ArrowLeft: "left", ArrowUp: "forward", ArrowRight: "right", ArrowDown: "back"}[event.key];
  if (steer && state && state.steering) { post("/api/step", {steer}); event.preventDefault(); }
  else if (event.key === "g" || event.key === " ") { post("/api/step", {greedy: true}); event.preventDefault(); }
  else if (event.key === "r") post("/api/run", {on: !(state && state.running)});
  else if (event.key === "n") resetEpisode();
});
poll();
setInterval(poll, 300);
</script>
</body>
</html>
)PAGE";
  return page;
}

}  // namespace sam::viewer
