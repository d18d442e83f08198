// The headless Chromium test of the web build (dist/), run by
// scripts/web-test.sh, which serves dist/ on 127.0.0.1 and passes:
//   BASE_URL    the served page, e.g. http://127.0.0.1:PORT/
//   LINK        the #d= link of assets/mickey.json (made by `pnp-sketch link`)
//   BIG_LINK    the link of a drawing the editor refines in parallel
//   OUT_DIR     where screenshots, the downloaded file and results.json go
//   CHROMIUM    Debian's chromium binary
// playwright-core drives Debian's chromium (no browser download). Each
// check is one line, PASS or FAIL; the last line is "N passed, M failed".
// The measurements (first frame, drag frame rate) are written to
// OUT_DIR/results.json and are not asserted.
import { chromium } from "playwright-core";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";

const BASE_URL = process.env.BASE_URL;
const LINK = process.env.LINK;
const OUT_DIR = process.env.OUT_DIR;
const CHROMIUM = process.env.CHROMIUM || "/usr/lib/chromium/chromium";
if (!BASE_URL || !LINK || !OUT_DIR) {
  console.error("web_test: BASE_URL, LINK and OUT_DIR must be set");
  process.exit(2);
}
fs.mkdirSync(OUT_DIR, { recursive: true });

const FLAGS = [
  "--headless",
  "--no-sandbox",
  "--disable-gpu",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
  "--no-first-run",
  "--use-angle=swiftshader",
  "--enable-unsafe-swiftshader",
];

let passed = 0;
let failed = 0;
const results = {};
function check(name, ok, detail = "") {
  if (ok) passed += 1;
  else failed += 1;
  console.log(`${ok ? "PASS" : "FAIL"} ${name}${detail ? ": " + detail : ""}`);
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/// A page of the web build at `url`, with its console errors collected,
/// after its first frame (the page title is set by the editor).
async function open(context, url) {
  const page = await context.newPage();
  const errors = [];
  page.on("console", (m) => {
    if (m.type() === "error") errors.push(m.text());
  });
  page.on("pageerror", (e) => errors.push(String(e)));
  await page.goto(url);
  await page.waitForFunction(
    () => document.querySelector("#pnp_sketch_canvas")?.hasAttribute("data-first-frame-ms"),
    null,
    { timeout: 30000 },
  );
  // A few frames more, for fonts and the fit to the drawing.
  await frames(page, 3, 5000);
  return { page, errors };
}

/// Waits until the editor has drawn `n` more frames (or `timeout` ms have
/// passed: a frame is drawn only when something changes).
async function frames(page, n, timeout = 20000) {
  const start = Number(await attr(page, "data-frames"));
  try {
    await page.waitForFunction(
      ([s, k]) => Number(document.querySelector("#pnp_sketch_canvas").getAttribute("data-frames")) >= s + k,
      [start, n],
      { timeout },
    );
  } catch {
    // Nothing more to draw; the caller's check says whether that matters.
  }
}

const attr = (page, name) =>
  page.evaluate((n) => document.querySelector("#pnp_sketch_canvas").getAttribute(n), name);

/// The first point's place on the screen (`data-point0`, CSS pixels) once
/// it has stopped moving: the same over three reads 300 ms apart, or the
/// last read after 15 s. On a loaded machine the editor's first frames (the
/// fonts, the fit to the drawing) can come after the page has settled by
/// its frame count, and a drag aimed at an earlier place misses the point.
async function settledPoint0(page) {
  let last = "";
  let same = 0;
  for (let i = 0; i < 50 && same < 2; i++) {
    const now = (await attr(page, "data-point0")) || "0 0";
    same = now === last ? same + 1 : 0;
    last = now;
    await sleep(300);
  }
  return last.split(" ").map(Number);
}

/// A screenshot of the page, saved as OUT_DIR/NAME.png, and its pixels'
/// summary: the count of distinct colours (quantised) and a 64×40 grid of
/// grey levels to compare screenshots by.
async function shot(page, name) {
  const png = await page.screenshot({ path: path.join(OUT_DIR, `${name}.png`) });
  return page.evaluate(async (b64) => {
    const img = new Image();
    img.src = "data:image/png;base64," + b64;
    await img.decode();
    const c = document.createElement("canvas");
    c.width = img.width;
    c.height = img.height;
    const g = c.getContext("2d");
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    const colours = new Set();
    for (let i = 0; i < d.length; i += 4 * 7) {
      colours.add(((d[i] >> 3) << 10) | ((d[i + 1] >> 3) << 5) | (d[i + 2] >> 3));
    }
    const grid = [];
    const [gw, gh] = [64, 40];
    for (let gy = 0; gy < gh; gy++) {
      for (let gx = 0; gx < gw; gx++) {
        let sum = 0;
        let n = 0;
        const x0 = Math.floor((gx * c.width) / gw);
        const x1 = Math.floor(((gx + 1) * c.width) / gw);
        const y0 = Math.floor((gy * c.height) / gh);
        const y1 = Math.floor(((gy + 1) * c.height) / gh);
        for (let y = y0; y < y1; y += 2) {
          for (let x = x0; x < x1; x += 2) {
            const i = 4 * (y * c.width + x);
            sum += d[i] + d[i + 1] + d[i + 2];
            n += 1;
          }
        }
        grid.push(sum / Math.max(n, 1) / 3);
      }
    }
    return { colours: colours.size, grid };
  }, png.toString("base64"));
}

/// How many of the grid's cells differ by more than 2 grey levels.
function differ(a, b) {
  let n = 0;
  for (let i = 0; i < a.grid.length; i++) {
    if (Math.abs(a.grid[i] - b.grid[i]) > 2) n += 1;
  }
  return n;
}

/// A browser with a fresh profile (its own --user-data-dir, so that no
/// storage is left from an earlier run or an earlier part of this one).
const profiles = [];
async function launch() {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), "pnp-sketch-chromium-"));
  profiles.push(dir);
  return chromium.launchPersistentContext(dir, {
    executablePath: CHROMIUM,
    headless: true,
    args: FLAGS,
    viewport: { width: 1280, height: 800 },
    acceptDownloads: true,
  });
}
let context = await launch();

try {
  // 1. The default page: no console error, a canvas that is not blank.
  const t0 = Date.now();
  const { page, errors } = await open(context, BASE_URL);
  results.first_frame_ms = Number(await attr(page, "data-first-frame-ms"));
  results.load_to_settled_ms = Date.now() - t0;
  check("loads with no console error", errors.length === 0, errors.join(" | "));
  const base = await shot(page, "default");
  check("canvas is not blank", base.colours > 8, `${base.colours} colours`);
  const title = await page.title();
  check("the title names the drawing", title.startsWith("pnp-sketch — "), title);

  // 2. K (the combs) changes the pixels.
  await page.focus("#pnp_sketch_canvas");
  await page.keyboard.press("k");
  await frames(page, 2);
  const combs = await shot(page, "combs");
  const dk = differ(base, combs);
  check("K changes the pixels", dk > 5, `${dk} of 2560 cells differ`);
  await page.close();
  // The combs stay on in this profile's settings: the rest starts afresh.
  await context.close();
  context = await launch();

  // 3. A drawing in the fragment is shown, and the status bar names it.
  const mickey = await open(context, BASE_URL + LINK);
  const status = (await attr(mickey.page, "data-status")) || "";
  check(
    "the link's drawing is opened and named",
    status.startsWith("Opened the link's drawing: head"),
    status,
  );
  const linked = await shot(mickey.page, "mickey");
  const dm = differ(base, linked);
  check("the link's drawing differs from the default", dm > 20, `${dm} cells differ`);
  check("no console error with a link", mickey.errors.length === 0, mickey.errors.join(" | "));

  // 4. The drag frame rate on Mickey (a measurement, not asserted): the
  //    page itself drags the first point of the head around a circle for
  //    3 s, one mouse move per animation frame (as a browser delivers a real
  //    mouse's moves), and counts the frames the editor drew; the drag ends
  //    30 px from where it began.
  {
    const p = mickey.page;
    const [x0, y0] = await settledPoint0(p);
    const m = await p.evaluate(
      ([x0, y0]) =>
        new Promise((resolve) => {
          const c = document.querySelector("#pnp_sketch_canvas");
          const at = () => [Number(c.getAttribute("data-frames")), Number(c.getAttribute("data-cpu-ms"))];
          const ev = (type, x, y, buttons) =>
            c.dispatchEvent(
              new PointerEvent(type, { clientX: x, clientY: y, button: 0, buttons, bubbles: true, pointerType: "mouse" }),
            );
          const mv = (x, y) =>
            c.dispatchEvent(new MouseEvent("mousemove", { clientX: x, clientY: y, buttons: 1, bubbles: true }));
          mv(x0, y0);
          ev("pointerdown", x0, y0, 1);
          const before = at();
          const t0 = performance.now();
          let ticks = 0;
          function tick() {
            const t = performance.now() - t0;
            if (t < 3000) {
              ticks += 1;
              const a = (t / 1000) * 2 * Math.PI;
              mv(x0 + 40 * Math.sin(a), y0 + 40 * (1 - Math.cos(a)));
              requestAnimationFrame(tick);
            } else {
              const after = at();
              // The circle ends where it began: the drag ends 30 px off it,
              // so that the point has surely moved.
              mv(x0 + 30, y0 + 30);
              ev("pointerup", x0 + 30, y0 + 30, 0);
              resolve({ seconds: t / 1000, ticks, frames: after[0] - before[0], cpu: after[1] - before[1] });
            }
          }
          requestAnimationFrame(tick);
        }),
      [x0, y0],
    );
    await frames(p, 2);
    results.drag_seconds = m.seconds;
    results.drag_animation_frames = m.ticks;
    results.drag_frames = m.frames;
    results.drag_fps = m.frames / m.seconds;
    results.drag_cpu_ms_per_frame = m.cpu / Math.max(m.frames, 1);
    const moved = (await attr(p, "data-point0")) !== `${x0} ${y0}`;
    check("a drag moves Mickey's first point", moved);
    console.log(
      `measured: drag ${m.frames} frames in ${m.seconds.toFixed(2)} s = ${results.drag_fps.toFixed(1)} fps, ` +
        `${results.drag_cpu_ms_per_frame.toFixed(2)} ms of CPU per frame (eframe's stopwatch)`,
    );
  }

  // 4b. With the drag's unsaved changes: closing the tab asks first
  //     (beforeunload), and a new page of the same browser, with no link,
  //     opens the unsaved drawing from eframe's storage (saved every 5 s).
  {
    const p = mickey.page;
    let asked = "";
    const onDialog = (d) => {
      asked = d.type();
      d.dismiss();
    };
    p.on("dialog", onDialog);
    await p.close({ runBeforeUnload: true });
    await sleep(1000);
    p.off("dialog", onDialog);
    check("closing with unsaved changes asks first", asked === "beforeunload" && !p.isClosed(), asked);
    await sleep(5500);
    await frames(p, 1, 3000);
    const again = await open(context, BASE_URL);
    const st = (await attr(again.page, "data-status")) || "";
    check("a new page recovers the unsaved drawing", st === "Recovered the unsaved drawing of the last visit", st);
    await again.page.close();
  }

  // 5. Save (Ctrl+S, then a name in Save As, Enter) downloads the file.
  {
    const p = mickey.page;
    await p.focus("#pnp_sketch_canvas");
    await p.keyboard.press("Control+s");
    // The dialog opens, then its path field takes the keyboard a frame later.
    await frames(p, 4);
    await shot(p, "save-as");
    const download = p.waitForEvent("download", { timeout: 60000 });
    await p.keyboard.type("mickey-web.json");
    await frames(p, 1);
    await p.keyboard.press("Enter");
    const d = await download;
    const saved = path.join(OUT_DIR, "mickey-web.json");
    await d.saveAs(saved);
    check("Save downloads the drawing", d.suggestedFilename() === "mickey-web.json" && fs.statSync(saved).size > 100, d.suggestedFilename());
    await frames(p, 1);
    const st = (await attr(p, "data-status")) || "";
    check("the status says it was saved", st.startsWith("Saved mickey-web.json"), st);
    results.saved_file = saved;
  }
  await mickey.page.close();

  // 6. A bad fragment shows the message over the example, not a blank page.
  const bad = await open(context, BASE_URL + "#d=this*is*not*a*link");
  const err = (await attr(bad.page, "data-error")) || "";
  check("a bad link shows its message", err.startsWith("link: not base64url"), err);
  const badShot = await shot(bad.page, "bad-link");
  check("a bad link's page is not blank", badShot.colours > 8, `${badShot.colours} colours`);
  await bad.page.close();

  // 7. A drawing the editor refines with rayon's par_iter (two full
  //    recomputes of 64,000 refined pairs each) opens on one thread.
  if (process.env.BIG_LINK) {
    const big = await open(context, BASE_URL + process.env.BIG_LINK);
    const st = (await attr(big.page, "data-status")) || "";
    check("a parallel-refined drawing opens", st.startsWith("Opened the link's drawing: big a, big b"), st);
    check("no console error with it", big.errors.length === 0, big.errors.join(" | "));
    const s = await shot(big.page, "big");
    check("it is drawn", differ(base, s) > 20);
    await big.page.close();
  }
} catch (e) {
  check("the test ran to its end", false, String(e && e.stack ? e.stack : e));
} finally {
  await context.close();
  for (const dir of profiles) fs.rmSync(dir, { recursive: true, force: true });
}

fs.writeFileSync(path.join(OUT_DIR, "results.json"), JSON.stringify(results, null, 2) + "\n");
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
