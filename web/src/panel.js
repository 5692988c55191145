// The panel beside the scene: a slider per joint, the three Jacobians, the manipulability
// measures, the end-effector pose and the singularity warning, all written from the API's
// state (spec/CONVENTIONS.md §12).
import { degrees, fixed, significant } from "./format.js";

const FRAMES = [
  ["space", "J_space", "[V_s] = Ṫ T⁻¹: ω and the velocity of the point at the world origin, world axes"],
  ["body", "J_body", "[V_b] = T⁻¹ Ṫ = Ad(T⁻¹) V_s: end-effector axes"],
  ["hybrid", "J_hybrid", "ω and ṗ of the end-effector origin, world axes (the DH z × (o_n − o_j) form)"],
];
const MEASURES = [
  ["yoshikawa", "Yoshikawa √det(A Aᵀ)"],
  ["condition", "condition s_max / s_min"],
  ["inverse_condition", "inverse condition s_min / s_max"],
  ["min_singular_value", "smallest singular value"],
  ["isotropy", "isotropy"],
];
const ROW_NAMES = ["ω_x", "ω_y", "ω_z", "v_x", "v_y", "v_z"]; // the rows of order wv, by index

/** `label`: ω_x for omega_x. */
function rowLabel(label) {
  return label.replace("omega", "ω");
}

function element(tag, attributes = {}, text = "") {
  const node = document.createElement(tag);
  for (const [name, value] of Object.entries(attributes)) node.setAttribute(name, value);
  if (text) node.textContent = text;
  return node;
}

/** Writes `value` into a table cell: rounded for the eye, whole in data-value. */
function setCell(cell, value, text) {
  if (cell.textContent !== text) cell.textContent = text;
  cell.dataset.value = value === null ? "inf" : String(value);
  cell.classList.toggle("zero", value !== null && Math.abs(value) < 5e-5);
}

/** One slider, number field and degree reading per joint; `onInput(i, value, timeStamp)`. */
export class Joints {
  constructor(container, info, onInput) {
    this.rows = info.joints.map((joint, i) => {
      const row = element("div", { class: "joint" });
      const unit = joint.type === "prismatic" ? "m" : "rad";
      const [lo, hi] = joint.range;
      const title = `${joint.name}: ${joint.type}, ${unit}` + (joint.limits.every((x) => x === null)
        ? ", no limits (slider from the sampling range)" : `, limits [${joint.limits.map((x) => x ?? "∞")}]`);
      row.append(element("span", { class: "name", title }, `${i + 1} ${joint.name}`));
      const slider = element("input", { type: "range", min: lo, max: hi, step: "0.001", "aria-label": joint.name,
                                        "data-joint": i });
      const number = element("input", { type: "number", min: lo, max: hi, step: "any", "aria-label": `${joint.name} (${unit})` });
      const reading = element("span", { class: "deg" });
      slider.addEventListener("input", (event) => onInput(i, Number(slider.value), event.timeStamp));
      number.addEventListener("change", (event) => {
        const value = Math.min(hi, Math.max(lo, Number(number.value)));
        if (Number.isFinite(value)) onInput(i, value, event.timeStamp);
      });
      row.append(slider, number, reading);
      container.append(row);
      return { slider, number, reading, prismatic: joint.type === "prismatic" };
    });
  }

  /** Shows q (without firing input events); joints whose value is shown already stay as they are. */
  show(q) {
    this.rows.forEach((row, i) => {
      if (row.shown === q[i]) return;
      row.shown = q[i];
      row.slider.value = String(q[i]);
      row.number.value = String(q[i]);
      row.reading.textContent = row.prismatic ? `${fixed(q[i] * 1000, 1)} mm` : degrees(q[i]);
    });
  }
}

/** A table of `rows` x `columns` cells, with row and column headers; returns the cells. */
function matrixTable(container, id, caption, columnNames, columnTitles, rowCount) {
  if (caption) {
    const captionNode = element("div", { class: "caption" });
    captionNode.innerHTML = caption;
    container.append(captionNode);
  }
  const table = element("table", { id });
  const head = element("tr");
  head.append(element("th"));
  columnNames.forEach((name, j) => head.append(element("th", { scope: "col", title: columnTitles[j] ?? "" }, name)));
  const thead = element("thead");
  thead.append(head);
  const tbody = element("tbody");
  const rowHeaders = [];
  const cells = [];
  for (let r = 0; r < rowCount; r++) {
    const tr = element("tr", r === 3 && rowCount === 6 ? { class: "block-start" } : {});
    const header = element("th", { scope: "row" });
    rowHeaders.push(header);
    tr.append(header);
    cells.push(columnNames.map(() => {
      const td = element("td");
      tr.append(td);
      return td;
    }));
    tbody.append(tr);
  }
  table.append(thead, tbody);
  container.append(table);
  return { table, rowHeaders, cells };
}

/** The space, body and hybrid Jacobians as live tables, rows in the state's order. */
export class Jacobians {
  constructor(container, info) {
    const columns = info.joints.map((_, j) => `q${j + 1}`);
    const titles = info.joints.map((joint) => joint.name);
    this.tables = FRAMES.map(([frame, key, definition]) => ({
      key,
      ...matrixTable(container, key, `<b>${key}</b> <span class="definition">${definition}</span>`, columns, titles, 6),
    }));
  }

  show(state) {
    for (const { key, rowHeaders, cells } of this.tables) {
      const J = state[key];
      state.rows.forEach((label, r) => {
        rowHeaders[r].textContent = rowLabel(label);
        cells[r].forEach((cell, j) => setCell(cell, J[r][j], fixed(J[r][j])));
      });
    }
  }
}

/** The manipulability measures of the task rows and their singular values. */
export class Measures {
  constructor(container, info) {
    const rows = info.measure_rows.map((r) => ROW_NAMES[r]).join(", ");
    const caption = element("div", { class: "caption" });
    caption.innerHTML = `rows (${rows}) of J_hybrid <span class="definition">(m/s per rad/s)</span>`;
    container.append(caption);
    const table = element("table", { id: "manipulability" });
    const tbody = element("tbody");
    this.cells = {};
    for (const [measure, label] of [...MEASURES, ["singular_values", "singular values"]]) {
      const tr = element("tr");
      tr.append(element("th", { scope: "row" }, label));
      this.cells[measure] = element("td", { "data-measure": measure });
      tr.append(this.cells[measure]);
      tbody.append(tr);
    }
    table.append(tbody);
    container.append(table);
  }

  show(state) {
    for (const [measure] of MEASURES) {
      const value = state.manipulability[measure];
      setCell(this.cells[measure], value, significant(value));
    }
    const values = state.ellipsoids.velocity.singular_values;
    this.cells.singular_values.textContent = values.map((s) => significant(s)).join(", ");
    this.cells.singular_values.dataset.value = values.join(",");
  }
}

/** The end-effector pose T (4 x 4). */
export class Pose {
  constructor(container) {
    const { cells, rowHeaders } = matrixTable(container, "T", "", ["x_e", "y_e", "z_e", "p"], [], 4);
    ["x", "y", "z", ""].forEach((label, r) => { rowHeaders[r].textContent = label; });
    this.cells = cells;
  }

  show(state) {
    this.cells.forEach((row, r) => row.forEach((cell, c) => setCell(cell, state.T[r][c], fixed(state.T[r][c]))));
  }
}

/** The warning near a singularity, naming the joints that the lost directions involve. */
export function showSingularity(box, state) {
  const s = state.singularity;
  box.hidden = !s.near;
  box.classList.toggle("singular", s.rank < s.full_rank);
  if (!s.near) {
    box.textContent = "";
    return;
  }
  const rows = s.rows.map((r) => ROW_NAMES[r]).join(", ");
  const joints = s.joints_involved.map((j, k) => `${j + 1} (${s.joint_names_involved[k]})`).join(", ");
  const where = s.rank < s.full_rank ? `At a singularity: rank ${s.rank} of ${s.full_rank}` : "Near a singularity";
  const lost = s.lost_directions.map((d) => `(${d.map((x) => fixed(x, 2)).join(", ")})`).join(", ");
  const labels = state.rows.map((label) => rowLabel(label) + (label.startsWith("v") ? "/L" : ""));
  box.innerHTML = "";
  box.append(element("b", {}, `${where}: `),
    document.createTextNode(`s_min / s_max = ${significant(s.ratio, 3)} < ${s.threshold} in the rows (${rows}) of `
      + `J_hybrid, linear rows divided by L = ${fixed(s.length, 2)} m. Joints involved: ${joints || "none"}. `
      + `Lost direction${s.lost_directions.length > 1 ? "s" : ""} (${labels.join(", ")}): ${lost}.`));
  box.dataset.joints = s.joints_involved.join(",");
}
