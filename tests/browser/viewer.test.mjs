// Plays twopalm's HTML plan viewer in headless chromium (Debian's) through playwright-core:
// the page loads offline with no errors, the slider moves the drawn part, the step label is
// the plan's step at the slider's time, Play advances and Pause stops, played to the end it
// stops and marks the end (its "twopalm-ended" event), and a screenshot is taken. Usage: node viewer.test.mjs VIEWER.html PLAN.json SCREENSHOT.png
import { readFileSync } from "node:fs";
import { resolve } from "node:path";
import { pathToFileURL } from "node:url";
import { chromium } from "playwright-core";

const [htmlPath, planPath, shotPath] = process.argv.slice(2);
if (!htmlPath || !planPath || !shotPath) {
  console.error("usage: node viewer.test.mjs VIEWER.html PLAN.json SCREENSHOT.png");
  process.exit(2);
}
const plan = JSON.parse(readFileSync(planPath, "utf8"));
const url = pathToFileURL(resolve(htmlPath)).href;

let failures = 0;
function check(ok, what) {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
  if (!ok) failures++;
}

// The plan's step at time t, from the plan file alone: the last sample at or before t, and
// the first step whose last sample is not before it.
const times = plan.trajectory.map((s) => s.t_s);
function expectedStep(t) {
  let i = 0;
  while (i + 1 < times.length && times[i + 1] <= t) i++;
  return plan.steps.findIndex((s) => s.trajectory_end >= i);
}

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
  headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--disable-background-networking"],
});
try {
  const page = await browser.newPage({ viewport: { width: 840, height: 900 } });
  const problems = [];
  page.on("pageerror", (e) => problems.push(`page error: ${e.message}`));
  page.on("console", (m) => {
    if (m.type() === "error" || m.type() === "warning") problems.push(`console ${m.type()}: ${m.text()}`);
  });
  // Offline: the viewer must ask for nothing but itself.
  const asked = [];
  await page.route("**/*", (route) => {
    const u = route.request().url();
    if (u === url) return route.continue();
    asked.push(u);
    return route.abort();
  });
  await page.goto(url);

  const slider = page.locator("#slider");
  const label = page.locator("#step");
  const partPose = () => page.locator("#part").getAttribute("transform");
  const max = Number(await slider.getAttribute("max"));
  check(max === Math.round(times.at(-1) * 1000), `the slider spans the plan's ${times.at(-1)} s (max ${max} ms)`);

  // At a time: the label's step, its text, the highlighted list entry.
  async function labelMatches(ms) {
    const want = expectedStep(ms / 1000);
    const s = plan.steps[want];
    const got = Number(await label.getAttribute("data-step"));
    const kind = await label.getAttribute("data-kind");
    const text = await label.textContent();
    const current = await page.locator("#steps li.current").getAttribute("data-step");
    check(
      got === want && kind === s.kind && text === `step ${want}: ${s.description}` && Number(current) === want,
      `at ${ms} ms the label is step ${want} (${s.kind}): "${text}"`,
    );
  }

  const start = await partPose();
  await labelMatches(0);
  // Advance the slider through the plan: to the middle of each of a few steps spread over
  // it, where the planned part has moved since the last stop.
  const picks = [...new Set([1, 2, Math.floor(plan.steps.length / 2), plan.steps.length - 2, plan.steps.length - 1])]
    .filter((k) => k > 0 && k < plan.steps.length);
  let before = start;
  let beforeSample = 0;
  for (const k of picks) {
    const first = plan.steps[k - 1].trajectory_end + 1;
    const mid = Math.floor((first + plan.steps[k].trajectory_end) / 2);
    const ms = Math.round(times[mid] * 1000);
    await slider.fill(String(ms));
    const now = await partPose();
    const a = plan.trajectory[beforeSample].part;
    const b = plan.trajectory[mid].part;
    const moved = Math.hypot(a.x_mm - b.x_mm, a.y_mm - b.y_mm) > 0.5 || Math.abs(a.theta_deg - b.theta_deg) > 0.5;
    if (moved) {
      check(now !== before, `slider to ${ms} ms (step ${k}): the part's drawn pose changes: ${before} → ${now}`);
    } else {
      check(now === before, `slider to ${ms} ms (step ${k}): the planned part did not move, nor does the drawing`);
    }
    await labelMatches(ms);
    before = now;
    beforeSample = mid;
  }
  // The step boundaries: the last sample of a step and the first of the next.
  for (const k of [0, Math.floor(plan.steps.length / 2)]) {
    const end = plan.steps[k].trajectory_end;
    for (const i of [end, end + 1]) {
      if (i < times.length && (i === 0 || times[i] > times[i - 1])) {
        const ms = Math.round(times[i] * 1000);
        await slider.fill(String(ms));
        await labelMatches(ms);
      }
    }
  }
  await slider.fill("0");
  check((await partPose()) === start, "back at 0 ms the part is drawn where it started");

  // With --simulate, the engine's part is drawn too, and it moves with the slider.
  if ((await page.locator("#sim").count()) > 0) {
    const simPose = () => page.locator("#sim").getAttribute("transform");
    const simStart = await simPose();
    await slider.fill(String(Math.round(times.at(-1) * 500)));
    const simMid = await simPose();
    check(simMid !== simStart, `the simulated part's drawn pose changes: ${simStart} → ${simMid}`);
    await slider.fill("0");
  }

  // Play runs the clock, Pause stops it, and played to the end the viewer marks the end. Each
  // check waits for something the page does (the slider moving, animation frames passing, the
  // viewer's "twopalm-ended" event), never for a fixed time: a deadline only turns a page that
  // never gets there into a failure instead of a hang.
  const DEADLINE_MS = 120000;
  async function within(promise, what) {
    let timer;
    const late = new Promise((_, fail) => {
      timer = setTimeout(() => fail(new Error(`no ${what} within ${DEADLINE_MS / 1000} s`)), DEADLINE_MS);
    });
    try {
      return await Promise.race([promise, late]);
    } catch (e) {
      check(false, e.message);
      return undefined;
    } finally {
      clearTimeout(timer);
    }
  }
  // Resolves after n animation frames of the page: the frames in which a playing viewer moves.
  const frames = (n) =>
    page.evaluate(
      (n) =>
        new Promise((done) => {
          let k = 0;
          const tick = () => (++k >= n ? done(k) : requestAnimationFrame(tick));
          requestAnimationFrame(tick);
        }),
      n,
    );
  const playText = () => page.locator("#play").textContent();

  await page.locator("#play").click();
  await within(
    page.waitForFunction(() => Number(document.getElementById("slider").value) > 0, null, { timeout: 0 }),
    "slider movement after Play",
  );
  const playing = Number(await slider.inputValue());
  check(playing > 0 && (await playText()) === "Pause", `Play advances the slider (to ${playing} ms) and offers Pause`);
  await page.locator("#play").click();
  const paused = Number(await slider.inputValue());
  const waited = await within(frames(30), "30 animation frames after Pause");
  check(
    waited === 30 && Number(await slider.inputValue()) === paused && (await playText()) === "Play",
    `Pause stops it (at ${paused} ms, still there 30 animation frames later)`,
  );
  await labelMatches(paused);

  // Played on at 30×, the viewer reaches the plan's end, stops by itself and says so.
  check((await page.locator("body").getAttribute("data-ended")) === null, "not marked ended before the end");
  const endedEvent = page.evaluate(
    () => new Promise((done) => document.addEventListener("twopalm-ended", (e) => done(e.detail.t), { once: true })),
  );
  await page.locator("#speed").selectOption("30");
  await page.locator("#play").click();
  const endedAt = await within(endedEvent, `"twopalm-ended" event (the plan's ${times.at(-1)} s at 30×)`);
  const last = plan.steps.length - 1;
  check(
    endedAt === times.at(-1) &&
      (await page.locator("body").getAttribute("data-ended")) === "true" &&
      Number(await slider.inputValue()) === max &&
      (await playText()) === "Play",
    `played to the end: "twopalm-ended" at ${endedAt} s, body[data-ended], slider at ${max} ms, Play offered again`,
  );
  check(
    Number(await label.getAttribute("data-step")) === last,
    `at the end the label is the last step, ${last}`,
  );
  // Play again starts over from 0 and clears the mark.
  await page.locator("#play").click();
  check((await page.locator("body").getAttribute("data-ended")) === null, "Play after the end clears the mark");
  await page.locator("#play").click();

  // The screenshot: in the middle of the plan, both palms holding the part if they ever do.
  const held = plan.trajectory.findIndex((s, i) => s.palm1 && s.palm2 && i >= times.length / 3);
  const shotMs = Math.round(times[held >= 0 ? held : Math.floor(times.length / 2)] * 1000);
  await slider.fill(String(shotMs));
  await page.screenshot({ path: shotPath, fullPage: true });
  console.log(`screenshot at ${shotMs} ms: ${shotPath}`);

  check(asked.length === 0, `nothing fetched from outside (${asked.length} requests${asked.length ? ": " + asked.join(", ") : ""})`);
  check(problems.length === 0, `no script errors or warnings${problems.length ? ": " + problems.join("; ") : ""}`);
} finally {
  await browser.close();
}
if (failures > 0) {
  console.error(`${failures} browser check(s) failed`);
  process.exit(1);
}
console.log("the viewer plays in chromium");
