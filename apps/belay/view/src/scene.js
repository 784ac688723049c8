// The 3D view: the URDF visuals at the world poses `belay view` computed for every node
// (interpolated in between: positions linearly, orientations by slerp), the model's rope between
// its two named points, the wall the terms publish (with its gap), and the contact forces
// as arrows from each contact point, scaled by magnitude. World z is up.

import {
  AmbientLight,
  BoxGeometry,
  BufferGeometry,
  Color,
  ConeGeometry,
  CylinderGeometry,
  DirectionalLight,
  Float32BufferAttribute,
  Group,
  HemisphereLight,
  LineBasicMaterial,
  LineSegments,
  Matrix4,
  Mesh,
  MeshBasicMaterial,
  MeshStandardMaterial,
  PerspectiveCamera,
  Quaternion,
  Scene,
  SphereGeometry,
  Vector3,
  WebGLRenderer,
} from "three";
import { OrbitControls } from "three/addons/controls/OrbitControls.js";

const UP = new Vector3(0, 0, 1);
const Y = new Vector3(0, 1, 0);
const FORCE_COLOURS = { left: "#e4572e", right: "#17a398", rope: "#8e44ad" };
const FORCE_PALETTE = ["#e4572e", "#17a398", "#8e44ad", "#f2a541", "#3f88c5", "#c03221"];
const ROPE_COLOUR = "#ff8c00";

// True if this browser can give three.js a WebGL 2 context (checked without three.js, which
// would log an error).
export function webglAvailable() {
  try {
    const c = document.createElement("canvas");
    return !!c.getContext("webgl2");
  } catch (e) {
    return false;
  }
}

function geometryOf(v) {
  const [a, b, c] = v.size;
  switch (v.shape) {
    case "box":
      return new BoxGeometry(a, b, c);
    case "sphere":
      return new SphereGeometry(a, 24, 16);
    case "cylinder":
      // three's cylinders run along y, URDF's along z
      return new CylinderGeometry(a, a, c, 20).rotateX(Math.PI / 2);
    default:
      return new BoxGeometry(Math.max(a, 0.02), Math.max(b, 0.02), Math.max(c, 0.02));
  }
}

function materialOf(v, opacity) {
  const [r, g, b, a] = v.rgba;
  const alpha = a * opacity;
  return new MeshStandardMaterial({
    color: new Color(r, g, b),
    roughness: 0.55,
    metalness: 0.05,
    transparent: alpha < 1,
    opacity: alpha,
    depthWrite: alpha >= 1,
    wireframe: v.shape === "mesh",
  });
}

// An arrow along +y (shaft and head), set to a length by set().
class Arrow {
  constructor(colour) {
    // drawn over everything: a foot's arrow often points into the body
    const material = new MeshBasicMaterial({ color: colour, depthTest: false, transparent: true,
                                             opacity: 0.9 });
    this.group = new Group();
    this.group.renderOrder = 10;
    this.shaft = new Mesh(new CylinderGeometry(1, 1, 1, 12).translate(0, 0.5, 0), material);
    this.head = new Mesh(new ConeGeometry(1, 1, 16).translate(0, 0.5, 0), material);
    this.shaft.renderOrder = this.head.renderOrder = 10;
    this.group.add(this.shaft, this.head);
  }

  // From `origin` along `vector`; hidden when shorter than 1 cm.
  set(origin, vector) {
    const length = vector.length();
    this.group.visible = length > 0.01;
    if (!this.group.visible) return;
    const head = Math.min(0.1, 0.4 * length);
    const radius = 0.014;
    this.group.position.copy(origin);
    this.group.quaternion.setFromUnitVectors(Y, vector.clone().divideScalar(length));
    this.shaft.scale.set(radius, length - head, radius);
    this.head.position.set(0, length - head, 0);
    this.head.scale.set(radius * 3, head, radius * 3);
  }
}

// A cylinder between two points (the rope).
class Segment {
  constructor(radius, material) {
    this.mesh = new Mesh(new CylinderGeometry(radius, radius, 1, 10), material);
  }

  set(a, b) {
    const d = new Vector3().subVectors(b, a);
    const length = d.length();
    this.mesh.visible = length > 1e-6;
    if (!this.mesh.visible) return;
    this.mesh.position.addVectors(a, b).multiplyScalar(0.5);
    this.mesh.quaternion.setFromUnitVectors(Y, d.divideScalar(length));
    this.mesh.scale.set(1, length, 1);
  }
}

const vec = (a) => new Vector3(a[0], a[1], a[2]);

export class Scene3D {
  constructor(container, data, timeline) {
    this.data = data;
    this.timeline = timeline;
    this.container = container;
    this.renderer = new WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    this.renderer.setClearColor(new Color("#dfe4ea"));
    container.prepend(this.renderer.domElement);
    this.scene = new Scene();
    this.camera = new PerspectiveCamera(30, 1, 0.02, 200);
    this.camera.up.copy(UP);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.addEventListener("change", () => (this.dirty = true));
    this.scene.add(new HemisphereLight("#ffffff", "#8d939b", 1.6));
    this.scene.add(new AmbientLight("#ffffff", 0.35));
    const sun = new DirectionalLight("#ffffff", 1.8);
    sun.position.set(-3, -4, 6);
    this.scene.add(sun);

    const b = data.bounds;
    this.lo = vec(b.min);
    this.hi = vec(b.max);
    this.addWall();
    this.robot = this.addRobot(1.0);
    this.rope = null;
    if (data.rope) {
      this.rope = new Segment(0.012, new MeshStandardMaterial({ color: ROPE_COLOUR }));
      this.scene.add(this.rope.mesh);
    }
    this.arrows = data.contacts.map((c, i) => {
      const colour = FORCE_COLOURS[c.name] || FORCE_PALETTE[i % FORCE_PALETTE.length];
      const arrow = new Arrow(colour);
      this.scene.add(arrow.group);
      return arrow;
    });
    this.showForces = true;
    this.ghosts = [];
    this.follow = false;
    this.time = timeline.t0;
    this.renders = 0;
    this.resize();
    new ResizeObserver(() => this.resize()).observe(container);
    this.setCamera("side");
    this.setTime(timeline.t0);
  }

  // The contacts with a force control, for the page's legend.
  legend() {
    const out = [];
    this.data.contacts.forEach((c, i) => {
      if (c.control)
        out.push({ name: c.control, colour: FORCE_COLOURS[c.name] ||
                   FORCE_PALETTE[i % FORCE_PALETTE.length],
                   note: c.scale > 0 ? "0.5 m = " + Math.round(0.5 / c.scale) + " N" : "" });
    });
    if (this.data.rope) out.push({ name: "rope", colour: ROPE_COLOUR });
    return out;
  }

  addRobot(opacity) {
    const meshes = this.data.visuals.map((v) => {
      const m = new Mesh(geometryOf(v), materialOf(v, opacity));
      m.matrixAutoUpdate = true;
      this.scene.add(m);
      return m;
    });
    return meshes;
  }

  // The plane n.p + d = 0 as a slab behind it (on the side n points to), with a grid on its
  // face and, for a gap [z_lo, z_hi], no slab between those heights.
  addWall() {
    const w = this.data.wall;
    if (!w) return;
    const n = vec(w.normal).normalize();
    const p0 = n.clone().multiplyScalar(-w.offset);
    let v = UP.clone().sub(n.clone().multiplyScalar(UP.dot(n)));
    if (v.length() < 1e-6) v = new Vector3(0, 1, 0);
    v.normalize();
    const u = new Vector3().crossVectors(v, n).normalize();
    // extent: the motion's bounds projected on the plane, with a margin
    let umin = Infinity, umax = -Infinity, vmin = Infinity, vmax = -Infinity;
    for (const x of [this.lo.x, this.hi.x])
      for (const y of [this.lo.y, this.hi.y])
        for (const z of [this.lo.z, this.hi.z]) {
          const d = new Vector3(x, y, z).sub(p0);
          umin = Math.min(umin, d.dot(u));
          umax = Math.max(umax, d.dot(u));
          vmin = Math.min(vmin, d.dot(v));
          vmax = Math.max(vmax, d.dot(v));
        }
    umin -= 0.6; umax += 0.6; vmin -= 0.8; vmax += 0.6;
    let pieces = [[vmin, vmax]];
    if (w.gap && Math.abs(v.z) > 1e-6) {
      const a = (w.gap[0] - p0.z) / v.z;
      const c = (w.gap[1] - p0.z) / v.z;
      const [glo, ghi] = [Math.min(a, c), Math.max(a, c)];
      pieces = [[vmin, Math.min(glo, vmax)], [Math.max(ghi, vmin), vmax]].filter(
        ([s, e]) => e - s > 1e-6);
      // the gap: a dark translucent pane
      const pane = new Mesh(
        new BoxGeometry(0.002, umax - umin, ghi - glo),
        new MeshBasicMaterial({ color: "#400000", transparent: true, opacity: 0.12,
                                depthWrite: false }));
      this.place(pane, p0, n, u, v, 0.04, (umin + umax) / 2, (glo + ghi) / 2);
      this.scene.add(pane);
    }
    const thick = 0.06;
    const material = new MeshStandardMaterial({ color: "#b9b2a6", roughness: 0.95 });
    for (const [s, e] of pieces) {
      const slab = new Mesh(new BoxGeometry(thick, umax - umin, e - s), material);
      this.place(slab, p0, n, u, v, thick / 2, (umin + umax) / 2, (s + e) / 2);
      this.scene.add(slab);
    }
    // grid lines every 0.5 m on the face, just in front of it
    const points = [];
    const face = p0.clone().sub(n.clone().multiplyScalar(0.002));
    const at = (a, b) => face.clone().add(u.clone().multiplyScalar(a)).add(v.clone().multiplyScalar(b));
    const inside = (b) => pieces.some(([s, e]) => b >= s - 1e-9 && b <= e + 1e-9);
    const step = 0.5;
    for (let a = Math.ceil(umin / step) * step; a <= umax; a += step)
      for (const [s, e] of pieces) points.push(at(a, s), at(a, e));
    for (let b = Math.ceil(vmin / step) * step; b <= vmax; b += step)
      if (inside(b)) points.push(at(umin, b), at(umax, b));
    const grid = new BufferGeometry();
    grid.setAttribute("position", new Float32BufferAttribute(points.flatMap((p) => [p.x, p.y, p.z]), 3));
    this.scene.add(new LineSegments(grid, new LineBasicMaterial({ color: "#8a8377" })));
  }

  // Places a box whose local (x, y, z) are (n, u, v) at p0 + a n + b u + c v.
  place(mesh, p0, n, u, v, a, b, c) {
    mesh.quaternion.setFromRotationMatrix(new Matrix4().makeBasis(n, u, v));
    mesh.position.copy(p0).add(n.clone().multiplyScalar(a)).add(u.clone().multiplyScalar(b))
      .add(v.clone().multiplyScalar(c));
  }

  // Sets each visual of `meshes` to its pose at time t.
  pose(meshes, t) {
    const { k, alpha } = this.timeline.locate(t);
    const P = this.data.poses;
    const a = P[k];
    const b = P[Math.min(k + 1, P.length - 1)];
    const qa = new Quaternion();
    const qb = new Quaternion();
    meshes.forEach((m, i) => {
      const o = 7 * i;
      m.position.set(a[o] + alpha * (b[o] - a[o]), a[o + 1] + alpha * (b[o + 1] - a[o + 1]),
                     a[o + 2] + alpha * (b[o + 2] - a[o + 2]));
      qa.set(a[o + 3], a[o + 4], a[o + 5], a[o + 6]);
      qb.set(b[o + 3], b[o + 4], b[o + 5], b[o + 6]);
      m.quaternion.slerpQuaternions(qa, qb, alpha);
    });
  }

  // A per-node point series at t, interpolated.
  point(series, t) {
    const { k, alpha } = this.timeline.locate(t);
    const a = series[k];
    const b = series[Math.min(k + 1, series.length - 1)];
    return new Vector3(a[0] + alpha * (b[0] - a[0]), a[1] + alpha * (b[1] - a[1]),
                       a[2] + alpha * (b[2] - a[2]));
  }

  setTime(t) {
    const before = this.data.base.length ? this.point(this.data.base, this.time) : null;
    this.time = t;
    this.pose(this.robot, t);
    if (this.rope) this.rope.set(this.point(this.data.rope.from, t), this.point(this.data.rope.to, t));
    const k = this.timeline.interval(t);
    this.data.contacts.forEach((c, i) => {
      const f = c.forces[Math.min(k, c.forces.length - 1)];
      if (!this.showForces || !c.forces.length || !f) {
        this.arrows[i].group.visible = false;
        return;
      }
      this.arrows[i].set(this.point(c.positions, t), vec(f).multiplyScalar(c.scale));
    });
    if (this.follow && before) {
      const shift = this.point(this.data.base, t).sub(before);
      this.camera.position.add(shift);
      this.controls.target.add(shift);
      this.controls.update();
    }
    this.dirty = true;
  }

  setForces(on) {
    this.showForces = on;
    this.setTime(this.time);
  }

  setFollow(on) {
    this.follow = on;
  }

  // `count` translucent copies of the robot (and rope) at evenly spaced times, as the paper's
  // snapshot figures; 0 removes them.
  setGhosts(count) {
    for (const g of this.ghosts) {
      for (const m of g) {
        this.scene.remove(m);
        m.geometry.dispose();
        m.material.dispose();
      }
    }
    this.ghosts = [];
    const tl = this.timeline;
    for (let i = 0; i < count; ++i) {
      const t = count > 1 ? tl.t0 + ((tl.t1 - tl.t0) * i) / (count - 1) : tl.t0;
      const opacity = 0.18 + 0.3 * (count > 1 ? i / (count - 1) : 1);
      const meshes = this.addRobot(opacity);
      this.pose(meshes, t);
      if (this.data.rope) {
        const seg = new Segment(0.006, new MeshStandardMaterial({
          color: ROPE_COLOUR, transparent: true, opacity, depthWrite: false }));
        seg.set(this.point(this.data.rope.from, t), this.point(this.data.rope.to, t));
        this.scene.add(seg.mesh);
        meshes.push(seg.mesh);
      }
      this.ghosts.push(meshes);
    }
    this.dirty = true;
  }

  // Camera presets, framing the whole motion: side (the wall on the right), back (behind the
  // robot, facing the wall), three_quarter, top.
  setCamera(name) {
    const c = this.lo.clone().add(this.hi).multiplyScalar(0.5);
    const size = this.hi.clone().sub(this.lo);
    const extent = Math.max(size.x, size.y, size.z * 1.0, 1.0);
    const fov = (this.camera.fov * Math.PI) / 180;
    const d = (0.62 * extent) / Math.tan(fov / 2) + 0.6;
    const dirs = {
      side: new Vector3(-0.08, -1, 0.04),
      back: new Vector3(-1, 0, 0),
      three_quarter: new Vector3(-0.45, -0.85, 0.3),
      top: new Vector3(-0.25, -0.08, 1),
    };
    const dir = (dirs[name] || dirs.side).clone().normalize();
    this.camera.position.copy(c).add(dir.multiplyScalar(d));
    this.controls.target.copy(c);
    this.controls.update();
    this.cameraName = name in dirs ? name : "side";
    this.dirty = true;
  }

  resize() {
    const r = this.container.getBoundingClientRect();
    const w = Math.max(1, Math.floor(r.width));
    const h = Math.max(1, Math.floor(r.height));
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.dirty = true;
  }

  // Renders if anything changed since the last frame.
  frame() {
    if (!this.dirty) return;
    this.dirty = false;
    this.renderer.render(this.scene, this.camera);
    this.renders++;
  }
}
