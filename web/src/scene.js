// The arm in 3-D (three.js): links through the frame origins of robot.frames(q), joint
// housings and screw axes from the columns of J_space, the end-effector and base frames,
// and the velocity and force ellipsoids, all placed from the API's state. World z is up.
// Nothing here is kinematics: each pose, axis and half-length is drawn as the API sent it.
import * as THREE from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";
import { CSS2DObject, CSS2DRenderer } from "three/addons/renderers/CSS2DRenderer.js";

const COLORS = {
  link: 0x404040, joint: 0x1f77b4, velocity: 0xff7f0e, force: 0x2c7fb8,
  axes: [0xd62728, 0x2ca02c, 0x1f77b4],
  screws: [0x9467bd, 0x8c564b, 0xe377c2, 0x17becf, 0xbcbd22, 0x7f7f7f, 0x2ca02c],
};
const UP = new THREE.Vector3(0, 1, 0); // the axis of three.js's cylinders and cones

/** The columns of a 4 x 4 pose (nested rows): origin and the x, y, z axes, as Vector3. */
function poseParts(T) {
  const column = (c) => new THREE.Vector3(T[0][c], T[1][c], T[2][c]);
  return { origin: column(3), axes: [column(0), column(1), column(2)] };
}

/** Places a unit cylinder or cone (along y, centred) from `a` to `b`, `radius` thick. */
function span(mesh, a, b, radius) {
  const direction = new THREE.Vector3().subVectors(b, a);
  const length = direction.length();
  mesh.visible = length > 1e-9;
  if (!mesh.visible) return;
  mesh.position.copy(a).addScaledVector(direction, 0.5);
  mesh.quaternion.setFromUnitVectors(UP, direction.divideScalar(length));
  mesh.scale.set(radius, length, radius);
}

/** Adds `node` to `group` and returns it. */
function adding(group, node) {
  group.add(node);
  return node;
}

function label(text) {
  const node = document.createElement("div");
  node.className = "label3d";
  node.textContent = text;
  return new CSS2DObject(node);
}

/** Three arrows, x red, y green, z blue, of `length` metres. */
class Triad extends THREE.Group {
  constructor(length, text = "") {
    super();
    this.arrows = COLORS.axes.map((color) => {
      const arrow = new THREE.ArrowHelper(UP, new THREE.Vector3(), length, color, 0.22 * length, 0.1 * length);
      this.add(arrow);
      return arrow;
    });
    if (text) {
      this.text = label(text);
      this.add(this.text);
    }
  }

  place(T) {
    const { origin, axes } = poseParts(T);
    this.arrows.forEach((arrow, k) => {
      arrow.position.copy(origin);
      arrow.setDirection(axes[k]);
    });
    this.text?.position.copy(origin);
  }
}

export class Scene {
  /** Throws when the browser has no WebGL. */
  constructor(container) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: false });
    this.renderer.setPixelRatio(window.devicePixelRatio);
    this.renderer.setClearColor(0xf7f7f5);
    container.append(this.renderer.domElement);
    this.labels = new CSS2DRenderer();
    Object.assign(this.labels.domElement.style, { position: "absolute", top: "0", left: "0", pointerEvents: "none" });
    container.append(this.labels.domElement);

    this.scene = new THREE.Scene();
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8a80, 2.2));
    this.sun = new THREE.DirectionalLight(0xffffff, 1.6);
    this.scene.add(this.sun);
    this.camera = new THREE.PerspectiveCamera(35, 1, 0.01, 100);
    this.camera.up.set(0, 0, 1);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener("change", () => this.render());
    this.robotGroup = null;
    this.userScale = 1;
    new ResizeObserver(() => this.resize()).observe(container);
  }

  /** Builds the meshes of a robot (GET /api/robot) and frames the camera on it. */
  setRobot(info) {
    if (this.robotGroup) {
      this.scene.remove(this.robotGroup);
      this.robotGroup.traverse((node) => { node.geometry?.dispose(); node.material?.dispose?.(); });
      this.robotGroup.traverse((node) => node.element?.remove());
    }
    const size = info.size;
    this.size = size;
    const group = new THREE.Group();
    this.robotGroup = group;
    this.scene.add(group);

    const grid = new THREE.GridHelper(4 * size, 16, 0xc8c8c0, 0xe0e0da);
    grid.rotation.x = Math.PI / 2; // into the world xy plane
    group.add(grid);
    group.add(new THREE.AxesHelper(0.12 * size));

    const cylinder = new THREE.CylinderGeometry(1, 1, 1, 16);
    const box = new THREE.CylinderGeometry(1, 1, 1, 4);
    const cone = new THREE.ConeGeometry(1, 1, 16);
    const linkMaterial = new THREE.MeshPhongMaterial({ color: COLORS.link, shininess: 40 });
    const jointMaterial = new THREE.MeshPhongMaterial({ color: COLORS.joint, shininess: 60 });
    const links = info.chain_size + 1; // segments base -> frame 1 -> ... -> frame n -> end effector
    const sphere = new THREE.SphereGeometry(1, 12, 8);
    this.links = Array.from({ length: links }, () => adding(group, new THREE.Mesh(cylinder, linkMaterial)));
    this.knuckles = Array.from({ length: links + 1 }, () => adding(group, new THREE.Mesh(sphere, linkMaterial)));
    this.housings = info.joints.map((joint) =>
      adding(group, new THREE.Mesh(joint.type === "prismatic" ? box : cylinder, jointMaterial)));

    this.screws = new THREE.Group();
    this.screwParts = info.joints.map((joint, i) => {
      const material = new THREE.MeshBasicMaterial({ color: COLORS.screws[i % COLORS.screws.length] });
      const line = new THREE.Mesh(cylinder, material);
      const head = new THREE.Mesh(cone, material);
      const text = label(`S${i + 1}`);
      text.element.style.color = `#${material.color.getHexString()}`;
      this.screws.add(line, head, text);
      return { line, head, text };
    });
    group.add(this.screws);

    this.effector = new Triad(0.18 * size, "e");
    this.base = new Triad(0.14 * size, "base");
    group.add(this.effector, this.base);
    this.linkFrames = new THREE.Group();
    this.linkTriads = Array.from({ length: info.chain_size }, () => adding(this.linkFrames, new Triad(0.08 * size)));
    this.linkFrames.visible = false;
    group.add(this.linkFrames);

    this.ellipsoids = {};
    for (const kind of ["velocity", "force"]) {
      const material = new THREE.MeshPhongMaterial({ color: COLORS[kind], transparent: true, opacity: 0.32,
                                                     depthWrite: false });
      const mesh = new THREE.Mesh(new THREE.SphereGeometry(1, 32, 16), material);
      mesh.matrixAutoUpdate = false;
      mesh.renderOrder = 1;
      group.add(mesh);
      this.ellipsoids[kind] = mesh;
    }
    this.ellipsoids.force.visible = false;
    this.baseScales = null; // set from the first state of this robot

    const target = info.planar ? new THREE.Vector3(0, 0, 0) : new THREE.Vector3(0, 0, 0.35 * size);
    const offset = info.planar ? new THREE.Vector3(0.15, -1.6, 3.4) : new THREE.Vector3(1.3, -1.65, 0.8);
    this.controls.target.copy(target);
    this.camera.position.copy(target).addScaledVector(offset, size);
    this.camera.near = 0.01 * size;
    this.camera.far = 100 * size;
    this.sun.position.set(2 * size, -3 * size, 5 * size);
    this.controls.update();
  }

  /** Places everything at a state (GET /api/state). */
  show(state) {
    const size = this.size;
    const frames = state.frames.map(poseParts);
    const points = [...frames.map((f) => f.origin), poseParts(state.T).origin];
    this.links.forEach((mesh, k) => span(mesh, points[k], points[k + 1], 0.022 * size));
    this.knuckles.forEach((mesh, k) => {
      mesh.position.copy(points[k]);
      mesh.scale.setScalar(0.03 * size);
    });
    state.screws.forEach((screw, i) => {
      const point = new THREE.Vector3(...screw.point);
      const direction = new THREE.Vector3(...screw.direction);
      const half = 0.06 * size;
      span(this.housings[i], point.clone().addScaledVector(direction, -half), point.clone().addScaledVector(direction, half),
           0.04 * size);
      const { line, head, text } = this.screwParts[i];
      const reach = 0.4 * size;
      const tip = point.clone().addScaledVector(direction, reach);
      span(line, point.clone().addScaledVector(direction, screw.type === "prismatic" ? 0 : -reach), tip, 0.004 * size);
      span(head, tip, tip.clone().addScaledVector(direction, 0.06 * size), 0.018 * size);
      text.position.copy(tip).addScaledVector(direction, 0.09 * size);
      const pitch = screw.pitch !== null && Math.abs(screw.pitch) > 1e-12 ? ` h = ${screw.pitch.toPrecision(3)} m/rad` : "";
      text.element.textContent = `S${i + 1}${pitch}`;
    });
    this.effector.place(state.T);
    this.base.place(state.frames[0]);
    this.linkTriads.forEach((triad, k) => triad.place(state.frames[k + 1]));
    this.state = state;
    if (!this.baseScales) this.baseScales = this.ellipsoidScales(state);
    this.placeEllipsoids();
  }

  /** Drawing scales (metres per m/s, per N), fixed at the robot's first state: its
   * velocity ellipsoid's longest half-axis is drawn 0.35 of the arm's size, its force
   * ellipsoid's shortest (always bounded) 0.1 of it. */
  ellipsoidScales(state) {
    const velocity = Math.max(...state.ellipsoids.velocity.lengths.filter((x) => x !== null));
    const force = Math.min(...state.ellipsoids.force.lengths.filter((x) => x !== null && x > 0));
    return { velocity: (0.35 * this.size) / (velocity > 1e-9 ? velocity : 1),
             force: (0.1 * this.size) / (Number.isFinite(force) ? force : 1) };
  }

  /** The drawing scale of an ellipsoid, metres per unit of its task (the slider included). */
  scaleOf(kind) {
    return this.baseScales[kind] * this.userScale;
  }

  placeEllipsoids() {
    const longest = 3 * this.size; // a force ellipsoid is unbounded at a singularity: drawn cut there
    const thinnest = 0.002 * this.size; // a planar ellipse, or a velocity ellipsoid that lost an axis
    for (const [kind, mesh] of Object.entries(this.ellipsoids)) {
      const { center, axes, lengths } = this.state.ellipsoids[kind];
      const drawn = lengths.map((x) => (x === null ? longest : Math.min(longest, Math.max(thinnest, x * this.scaleOf(kind)))));
      const a = (r, c) => axes[r][c] * drawn[c];
      mesh.matrix.set(a(0, 0), a(0, 1), a(0, 2), center[0],
                      a(1, 0), a(1, 1), a(1, 2), center[1],
                      a(2, 0), a(2, 1), a(2, 2), center[2],
                      0, 0, 0, 1);
      mesh.matrixWorldNeedsUpdate = true;
    }
  }

  setEllipsoidScale(factor) {
    this.userScale = factor;
    if (this.state) this.placeEllipsoids();
    this.render();
  }

  setVisible(part, visible) {
    const nodes = { screws: this.screws, velocity: this.ellipsoids.velocity, force: this.ellipsoids.force,
                    frames: this.linkFrames };
    nodes[part].visible = visible;
    if (part === "screws") this.screwParts.forEach(({ text }) => { text.element.style.display = visible ? "" : "none"; });
    this.render();
  }

  /** The 4 x 4 matrix (column-major, as three.js keeps it) that maps the unit sphere onto
   * the drawn ellipsoid: axes[:, i] * half-length[i] * scale, and the centre. */
  ellipsoidMatrix(kind) {
    return Array.from(this.ellipsoids[kind].matrix.elements);
  }

  resize() {
    const { clientWidth: width, clientHeight: height } = this.container;
    if (!width || !height) return;
    this.renderer.setSize(width, height);
    this.labels.setSize(width, height);
    this.camera.aspect = width / height;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  render() {
    if (!this.robotGroup) return;
    this.renderer.render(this.scene, this.camera);
    this.labels.render(this.scene, this.camera);
  }
}
