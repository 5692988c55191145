// The viewer's page: asks the API for the robot and its state at the sliders' q, and
// draws what comes back. The address (?robot=...&q=...&order=...) always holds the
// configuration shown, so that it can be shared. `window.diffkinViewer` is this page's
// state for scripts and tests: `ready` (a promise of the first drawing), `state` (the
// last answer of /api/state), `draws`, `latencies` (per slider move, docs/viewer.md),
// `measured(count)` and `scene`.
import { REVISION } from "three";
import { ApiError, get, qText } from "./api.js";
import { fixed } from "./format.js";
import { Jacobians, Joints, Measures, Pose, showSingularity } from "./panel.js";
import { Scene } from "./scene.js";

const $ = (id) => document.getElementById(id);

/** A promise of the moment after the next frame is presented: the next animation frame,
 * then a task after it (the frame's paint runs between the two). */
function afterNextPaint() {
  return new Promise((resolve) => requestAnimationFrame(() => {
    const channel = new MessageChannel();
    channel.port1.onmessage = () => resolve(performance.now());
    channel.port2.postMessage(null);
  }));
}

class Viewer {
  constructor() {
    this.latencies = []; // one record per slider move, in ms: total and its parts (docs/viewer.md)
    this.waiters = []; // promises of measured(count)
    this.draws = 0;
    this.waiting = []; // timeStamps of input events not yet drawn
    this.inFlight = false;
    this.pending = false;
    this.order = "wv";
    this.generation = 0; // counts the robots loaded: an answer for an earlier one is dropped
    this.addressTimer = null;
    this.ready = new Promise((resolve, reject) => { this.resolveReady = resolve; this.rejectReady = reject; });
  }

  async start() {
    $("three-version").textContent = `r${REVISION}`;
    try {
      this.scene = new Scene($("scene"));
    } catch (error) {
      this.scene = null;
      $("scene").innerHTML = `<p class="no-webgl">This browser gives the page no WebGL (${error.message}), so the arm is `
        + "not drawn; the numbers still are.</p>";
    }
    this.bindControls();
    const params = new URLSearchParams(location.search);
    const { body: listing } = await get("/api/robots");
    for (const { robot, name, dof } of listing.robots) {
      $("robot-select").append(new Option(`${name} (${robot}, ${dof} joints)`, robot));
    }
    if (params.get("order")) this.order = params.get("order");
    document.querySelector(`input[name=order][value=${this.order === "vw" ? "vw" : "wv"}]`).checked = true;
    try {
      await this.load(params.get("robot") ?? listing.default, params.get("q"));
    } catch (error) {
      if (!(error instanceof ApiError)) throw error;
      this.showError(error, "the address's robot");
      await this.load(listing.default);
    }
    this.resolveReady();
  }

  /** Shows robot `key`, at the q written in `qParam` (a string as in the address) or its default q. */
  async load(key, qParam = null) {
    this.generation += 1;
    this.waiting = [];
    const { body: info } = await get("/api/robot", { robot: key });
    this.info = info;
    $("robot-select").value = info.robot;
    $("robot-name").textContent = info.name;
    $("version").textContent = info.version;
    for (const id of ["joints", "jacobians", "measures", "pose"]) $(id).replaceChildren();
    this.joints = new Joints($("joints"), info, (i, value, timeStamp) => this.move(i, value, timeStamp));
    this.jacobians = new Jacobians($("jacobians"), info);
    this.measures = new Measures($("measures"), info);
    this.pose = new Pose($("pose"));
    this.scene?.setRobot(info);
    this.q = Float64Array.from(info.q);
    let state;
    try {
      state = await this.fetchState(qParam ?? qText(this.q));
    } catch (error) {
      if (!(error instanceof ApiError)) throw error;
      this.showError(error, "the address's configuration");
      this.order = this.order === "vw" ? "vw" : "wv";
      document.querySelector(`input[name=order][value=${this.order}]`).checked = true;
      state = await this.fetchState(qText(this.q));
    }
    this.q = Float64Array.from(state.q);
    this.draw(state);
    clearTimeout(this.addressTimer);
    this.updateAddress(); // at once for a robot's first state
    this.updateLegend();
  }

  async fetchState(q) {
    const { body, serverMs } = await get("/api/state", { robot: this.info.robot, q, order: this.order });
    body.serverMs = serverMs;
    return body;
  }

  bindControls() {
    for (const radio of document.querySelectorAll("input[name=order]")) {
      radio.addEventListener("change", () => { this.order = radio.value; this.request(); });
    }
    $("robot-select").addEventListener("change", (event) => {
      this.load(event.target.value).catch((error) => this.showError(error));
    });
    $("reset-q").addEventListener("click", () => { this.q = Float64Array.from(this.info.q); this.request(); });
    for (const part of ["screws", "velocity", "force", "frames"]) {
      $(`show-${part}`).addEventListener("change", (event) => this.scene?.setVisible(part, event.target.checked));
    }
    $("ellipsoid-scale").addEventListener("input", (event) => {
      this.scene?.setEllipsoidScale(10 ** Number(event.target.value));
      this.updateLegend();
    });
    $("share-copy").addEventListener("click", () => {
      $("share-url").select();
      navigator.clipboard?.writeText(location.href).catch(() => document.execCommand("copy"));
    });
  }

  /** A slider moved joint `i` to `value`; `timeStamp` is the input event's time. */
  move(i, value, timeStamp) {
    this.q[i] = value;
    this.waiting.push(timeStamp);
    this.request();
  }

  /** Asks for the state at the current q; one request at a time, the latest q next. */
  async request() {
    if (this.inFlight) {
      this.pending = true;
      return;
    }
    this.inFlight = true;
    const moves = this.waiting.splice(0);
    const generation = this.generation;
    const sent = performance.now();
    try {
      const state = await this.fetchState(qText(this.q));
      if (generation !== this.generation) return;
      const received = performance.now();
      this.draw(state);
      const drawn = performance.now();
      const presented = await afterNextPaint();
      for (const timeStamp of moves) {
        this.latencies.push({ total: presented - timeStamp, queued: sent - timeStamp, fetch: received - sent,
                              server: state.serverMs, draw: drawn - received, paint: presented - drawn, q: state.q });
      }
      this.waiters = this.waiters.filter(({ count, resolve }) => this.latencies.length < count || resolve());
      this.clearError();
    } catch (error) {
      if (generation === this.generation) this.showError(error);
    } finally {
      this.inFlight = false;
      if (this.pending) {
        this.pending = false;
        this.request();
      }
    }
  }

  /** A promise that `latencies` holds `count` records: scripts that time the page wait on
   * it instead of polling, which would take the page's time. */
  measured(count) {
    if (this.latencies.length >= count) return Promise.resolve();
    return new Promise((resolve) => this.waiters.push({ count, resolve }));
  }

  draw(state) {
    this.state = state;
    this.joints.show(state.q);
    this.jacobians.show(state);
    this.measures.show(state);
    this.pose.show(state);
    showSingularity($("singularity"), state);
    if (this.scene) {
      this.scene.show(state);
      this.scene.render();
    }
    this.draws += 1;
    // The address follows at most four times a second: browsers throttle faster history updates.
    if (!this.addressTimer) this.addressTimer = setTimeout(() => this.updateAddress(), 250);
  }

  /** Writes the last state's robot, q and order into the address and the share field. */
  updateAddress() {
    this.addressTimer = null;
    const { robot, q, order } = this.state;
    const address = new URL(location.href);
    address.search = `?robot=${encodeURIComponent(robot)}&q=${qText(q)}&order=${order}`;
    history.replaceState(null, "", address);
    $("share-url").value = address.href;
    $("api-link").href = `/api/state${address.search}`;
  }

  updateLegend() {
    if (!this.scene?.baseScales) return;
    $("ellipsoid-legend").textContent = `drawn: 1 m/s as ${fixed(this.scene.scaleOf("velocity"), 3)} m, `
      + `1 N as ${fixed(this.scene.scaleOf("force"), 3)} m`;
  }

  showError(error, what = "") {
    const box = $("error");
    box.hidden = false;
    box.textContent = `${what ? `${what}: ` : ""}[${error.code ?? "error"}] ${error.message}`;
    console.warn(`diffkin viewer: ${box.textContent}`);
  }

  clearError() {
    $("error").hidden = true;
  }
}

const viewer = new Viewer();
window.diffkinViewer = viewer;
viewer.start().catch((error) => {
  viewer.showError(error);
  viewer.rejectReady(error);
});
