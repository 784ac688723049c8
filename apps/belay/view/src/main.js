// belay view: the page's script. Reads the data `belay view` wrote into the page
// (<script id="belay-view-data">), builds the 3D view (when the result's model has a URDF) and
// the plots, and wires the controls: play / pause, time slider, speed, loop, camera presets,
// follow, force arrows, snapshots. The time shown is always one number, `time`, and every view
// follows it.
//
// The URL's hash sets the initial state: #t=0.5&camera=side&ghosts=8&plots=0&controls=0&
// speed=1&play=1&forces=0&follow=1. window.belayView is a small API for tests and scripts.

import { Plots } from "./plots.js";
import { Scene3D, webglAvailable } from "./scene.js";
import { Timeline, actionColours } from "./timeline.js";

function $(id) {
  return document.getElementById(id);
}

function hashOptions() {
  const out = {};
  for (const part of window.location.hash.replace(/^#/, "").split("&")) {
    if (!part) continue;
    const [k, v] = part.split("=");
    out[decodeURIComponent(k)] = v === undefined ? "1" : decodeURIComponent(v);
  }
  return out;
}

function fmt(x, digits = 4) {
  return Number.isFinite(x) ? x.toFixed(digits) : "?";
}

function header(data) {
  $("title").textContent = data.title + (data.model ? " (" + data.model + ")" : "");
  const s = data.stats || {};
  const parts = [String(data.status)];
  if (Number.isInteger(s.iterations)) parts.push(s.iterations + " iterations");
  if (Number.isFinite(s.objective)) parts.push("objective " + Number(s.objective.toPrecision(6)));
  if (Number.isFinite(s.constraint_violation))
    parts.push("violation " + s.constraint_violation.toExponential(1));
  const status = $("status");
  status.textContent = parts.join(", ");
  status.classList.toggle("failed", data.success === false);
  const notes = (data.notes || []).slice();
  if (!data.scene && data.no_scene_reason) notes.unshift("no 3D view: " + data.no_scene_reason);
  $("notes").textContent = notes.join("; ");
}

function main() {
  const data = JSON.parse($("belay-view-data").textContent);
  const options = hashOptions();
  header(data);
  const timeline = new Timeline(data.time, data.schedule);
  const seconds = data.time_label !== "node";
  let time = timeline.t0;
  let playing = false;
  let speed = Number($("speed").value);
  let last = null;

  let scene = null;
  const stage = $("stage");
  if (data.scene && webglAvailable()) {
    scene = new Scene3D(stage, data.scene, timeline);
    const legend = $("legend3d");
    for (const item of scene.legend()) {
      const span = document.createElement("span");
      const swatch = document.createElement("i");
      swatch.style.background = item.colour;
      span.append(swatch, document.createTextNode(item.name + (item.note ? " (" + item.note + ")" : "")));
      legend.appendChild(span);
    }
    if (data.scene.contacts.some((c) => c.control)) {
      const span = document.createElement("span");
      span.textContent = "arrows: the forces on the robot";
      legend.appendChild(span);
    }
  } else {
    const message = document.createElement("div");
    message.className = "message";
    message.textContent = data.scene
      ? "No 3D view: this browser has no WebGL 2."
      : "No 3D view: " + (data.no_scene_reason || "the model has no URDF") + ".";
    stage.appendChild(message);
    $("legend3d").remove();
    if (!data.scene) document.body.classList.add("plots-only");
    for (const id of ["camera-group"]) $(id).style.display = "none";
    for (const id of ["forces", "ghosts"]) $(id).parentElement.style.display = "none";
  }

  const slider = $("slider");
  slider.min = String(timeline.t0);
  slider.max = String(timeline.t1);
  const colours = actionColours(timeline.schedule);

  function seek(t) {
    time = timeline.clamp(t);
    update();
  }

  const plots = new Plots($("plots"), data.groups, timeline, seek);

  function update() {
    slider.value = String(time);
    const node = timeline.nearest(time);
    const action = timeline.action(time);
    $("time").textContent = (seconds ? "t = " + fmt(time) + " s / " + fmt(timeline.t1) + " s"
                                     : "node " + fmt(time, 2) + " / " + timeline.t1) +
                            "  \u00b7 node " + node + "/" + (timeline.nodes - 1);
    const readout = $("readout");
    readout.textContent = (seconds ? "t = " + fmt(time, 3) + " s" : "node " + node) +
                          (action ? "   action " + action : "");
    readout.style.borderLeft = action ? "6px solid " + colours[action] : "";
    if (scene) scene.setTime(time);
    plots.setTime(time);
  }

  function setPlaying(on) {
    playing = on && timeline.t1 > timeline.t0;
    if (playing && time >= timeline.t1) time = timeline.t0;
    last = null;
    $("play").textContent = playing ? "Pause" : "Play";
    $("play").classList.toggle("on", playing);
  }

  function setSpeed(s) {
    speed = s;
    const select = $("speed");
    if (![...select.options].some((o) => Number(o.value) === s)) {
      const o = document.createElement("option");
      o.value = String(s);
      o.textContent = s + "\u00d7";
      select.appendChild(o);
    }
    select.value = [...select.options].find((o) => Number(o.value) === s).value;
  }

  function setCamera(name) {
    if (!scene) return;
    scene.setCamera(name);
    for (const b of document.querySelectorAll("[data-camera]"))
      b.classList.toggle("on", b.dataset.camera === scene.cameraName);
  }

  function setGhosts(count) {
    if (!scene) return;
    $("ghosts").checked = count > 0;
    scene.setGhosts(count);
  }

  function showPlots(on) {
    $("show-plots").checked = on;
    document.body.classList.toggle("no-plots", !on && !!scene);
  }

  $("play").addEventListener("click", () => setPlaying(!playing));
  $("restart").addEventListener("click", () => seek(timeline.t0));
  slider.addEventListener("input", () => {
    time = Number(slider.value);
    update();
  });
  $("speed").addEventListener("change", () => (speed = Number($("speed").value)));
  $("follow").addEventListener("change", () => scene && scene.setFollow($("follow").checked));
  $("forces").addEventListener("change", () => scene && scene.setForces($("forces").checked));
  $("ghosts").addEventListener("change", () => setGhosts($("ghosts").checked ? 8 : 0));
  $("show-plots").addEventListener("change", () => showPlots($("show-plots").checked));
  for (const b of document.querySelectorAll("[data-camera]"))
    b.addEventListener("click", () => setCamera(b.dataset.camera));
  document.addEventListener("keydown", (ev) => {
    // a focused control (button, slider, select, checkbox) handles its own keys
    if (ev.target instanceof Element && ev.target.closest("input, select, button, textarea"))
      return;
    const node = timeline.nearest(time);
    if (ev.key === " ") setPlaying(!playing);
    else if (ev.key === "ArrowRight") seek(data.time[Math.min(node + 1, timeline.nodes - 1)]);
    else if (ev.key === "ArrowLeft") seek(data.time[Math.max(node - 1, 0)]);
    else if (ev.key === "Home") seek(timeline.t0);
    else if (ev.key === "End") seek(timeline.t1);
    else return;
    ev.preventDefault();
  });

  function tick(now) {
    if (playing) {
      if (last !== null) {
        time += ((now - last) / 1000) * speed * (seconds ? 1 : 10);
        if (time >= timeline.t1) {
          if ($("loop").checked) time = timeline.t0 + (time - timeline.t1);
          else {
            time = timeline.t1;
            setPlaying(false);
          }
          time = timeline.clamp(time);
        }
        update();
      }
      last = now;
    }
    if (scene) scene.frame();
    window.requestAnimationFrame(tick);
  }

  // initial state from the hash
  if (options.controls === "0") document.body.classList.add("no-controls");
  showPlots(options.plots !== "0");
  if (options.speed && Number(options.speed) > 0) setSpeed(Number(options.speed));
  if (options.camera) setCamera(options.camera);
  else setCamera("side");
  if (options.follow === "1" && scene) {
    $("follow").checked = true;
    scene.setFollow(true);
  }
  if (options.forces === "0" && scene) {
    $("forces").checked = false;
    scene.setForces(false);
  }
  if (options.ghosts) setGhosts(Math.max(0, Math.min(50, parseInt(options.ghosts, 10) || 0)));
  if (options.t !== undefined && Number.isFinite(Number(options.t))) time = timeline.clamp(Number(options.t));
  update();
  if (scene) scene.resize();
  plots.redraw();
  if (options.play === "1") setPlaying(true);
  window.requestAnimationFrame(tick);

  window.belayView = {
    ready: true,
    hasScene: !!scene,
    t0: timeline.t0,
    t1: timeline.t1,
    time: () => time,
    setTime: (t) => seek(t),
    play: () => setPlaying(true),
    pause: () => setPlaying(false),
    playing: () => playing,
    setSpeed,
    setCamera,
    setGhosts,
    showPlots,
    renders: () => (scene ? scene.renders : 0),
    plots: () => plots.plots.length,
  };
}

main();
