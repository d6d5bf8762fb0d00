// legbench dashboard page: the live feed (/ws, messages of bench/dashboard/live_runs.h) and past runs
// (/api/runs), drawn with Chart.js. The server already downsampled: each point is the min/max/last of
// what the loop sent in ~20 ms, so the min/max band keeps spikes visible at a browser's rate.
// `window.legbench` is the page's state, for the console and for the browser tests. The benches'
// panels and the operator's actions are bench.js's (window.legbenchBenches).
'use strict';

(function () {
  const JOINTS = ['knee', 'ankle_pf', 'ankle_ie'];
  const COLORS = { knee: '#1565c0', ankle_pf: '#2e7d32', ankle_ie: '#ef6c00' };
  const LIVE_WINDOW_S = 10;       // the live plots show the last 10 s of run time
  const KEPT_POINTS = 4000;       // per stream and run, in the page

  const params = new URLSearchParams(location.search);
  const token = params.get('token');
  const withToken = (url) => (token ? url + (url.includes('?') ? '&' : '?') + 'token=' + encodeURIComponent(token) : url);

  const state = {
    connected: false,
    messages: 0,
    drops: 0,
    daemons: null,
    runs: new Map(),   // run id -> {id, info, status, events, acceptance, points: {joints, contact}, names, state}
    shown: null,       // the run id shown in live mode
    mode: 'live',      // 'live' | 'past'
    past: null,        // the past run shown
    phasesSeen: [],    // phases of the shown run, in order
    pointsDrawn: {},   // canvas id -> points in its first dataset
  };
  window.legbench = state;

  const $ = (id) => document.getElementById(id);
  const fmt = (v, digits = 1) => (typeof v === 'number' && isFinite(v) ? v.toFixed(digits) : '–');
  // A check's state (bench/telemetry/check_state.h): 'passed', 'failed' or 'not_judged'; a summary.json
  // from before the state has only its boolean `passed`. Anything else is no pass.
  const checkState = (c) => (c.state === 'passed' || c.state === 'failed' || c.state === 'not_judged' ? c.state
    : c.state === undefined && c.passed === true ? 'passed' : 'failed');
  // As every other output says it (bench/report/verdict_text.h): "PASS (2 checks not judged)".
  const verdictText = (passed, notJudged) => (passed ? 'PASS' : 'FAIL') +
    (notJudged > 0 ? ' (' + notJudged + (notJudged === 1 ? ' check' : ' checks') + ' not judged)' : '');
  const notJudgedOf = (checks) => (checks || []).filter((c) => checkState(c) === 'not_judged').length;

  // ---- charts ---------------------------------------------------------------------------------

  // A chart of some series of one stream. A series with `band` also gets its min/max envelope.
  function makeChart(canvasId, title, yTitle, stream, series) {
    const datasets = [];
    const bindings = [];
    for (const s of series) {
      if (s.band) {
        datasets.push({ label: s.label + ' max', data: [], borderWidth: 0, pointRadius: 0,
                        backgroundColor: s.color + '33', fill: '+1' });
        bindings.push({ name: s.name, field: 'max' });
        datasets.push({ label: s.label + ' min', data: [], borderWidth: 0, pointRadius: 0, fill: false });
        bindings.push({ name: s.name, field: 'min' });
      }
      datasets.push({ label: s.label, data: [], borderColor: s.color, borderWidth: 1.5, pointRadius: 0,
                      borderDash: s.dash ? [5, 4] : [], fill: false });
      bindings.push({ name: s.name, field: 'last', main: true });
    }
    const chart = new Chart($(canvasId), {
      type: 'line',
      data: { datasets },
      options: {
        animation: false, parsing: false, normalized: true, spanGaps: true,
        maintainAspectRatio: false, responsive: true,
        interaction: { mode: 'nearest', intersect: false },
        plugins: {
          title: { display: true, text: title },
          legend: { labels: { boxWidth: 12, filter: (item) => !/ (min|max)$/.test(item.text) } },
          tooltip: { enabled: false },
        },
        scales: {
          x: { type: 'linear', title: { display: true, text: 'run time (s)' } },
          y: { title: { display: true, text: yTitle } },
        },
      },
    });
    return { id: canvasId, chart, stream, bindings, dirty: false };
  }

  const charts = [];
  function buildCharts() {
    for (const j of JOINTS) {
      charts.push(makeChart('chart-angle-' + j, j + ' angle', 'deg', 'joints', [
        { name: j + '.target_deg', label: 'target', color: '#555555', dash: true },
        { name: j + '.actual_deg', label: 'actual', color: COLORS[j], band: true },
      ]));
    }
    for (const j of JOINTS) {
      charts.push(makeChart('chart-torque-' + j, j + ' torque', 'N m', 'joints', [
        { name: j + '.commanded_torque_Nm', label: 'commanded', color: '#555555', dash: true },
        { name: j + '.actual_torque_Nm', label: 'actual', color: COLORS[j], band: true },
      ]));
    }
    charts.push(makeChart('chart-following-error', 'following error', 'deg', 'joints',
      JOINTS.map((j) => ({ name: j + '.following_error_deg', label: j, color: COLORS[j], band: true }))));
    charts.push(makeChart('chart-contact', 'ground contact force (vertical)', 'N', 'contact', [
      { name: 'heel_force_y_N', label: 'heel', color: '#6a1b9a' },
      { name: 'toe_force_y_N', label: 'toe', color: '#00838f' },
      { name: 'total_force_y_N', label: 'total', color: '#222222', band: true },
    ]));
  }

  function clearCharts() {
    for (const c of charts) {
      for (const d of c.chart.data.datasets) d.data = [];
      c.dirty = true;
    }
    scheduleDraw();
  }

  // Appends points of a stream (names = the stream's series names) to the charts that show it.
  function addPoints(stream, names, points, windowed) {
    for (const c of charts) {
      if (c.stream !== stream) continue;
      c.bindings.forEach((b, i) => {
        const index = names.indexOf(b.name);
        if (index < 0) return;
        const data = c.chart.data.datasets[i].data;
        for (const p of points) {
          const y = p[b.field][index];
          data.push({ x: p.t[1], y: y === null ? NaN : y });
        }
        if (windowed && data.length) {
          const from = data[data.length - 1].x - LIVE_WINDOW_S;
          let cut = 0;
          while (cut < data.length && data[cut].x < from) cut++;
          if (cut) data.splice(0, cut);
        }
      });
      c.dirty = true;
    }
    scheduleDraw();
  }

  let drawScheduled = false;
  function scheduleDraw() {
    if (drawScheduled) return;
    drawScheduled = true;
    requestAnimationFrame(() => {
      drawScheduled = false;
      for (const c of charts) {
        if (!c.dirty) continue;
        c.dirty = false;
        c.chart.update('none');
        const main = c.bindings.findIndex((b) => b.main);
        const n = c.chart.data.datasets[main].data.length;
        state.pointsDrawn[c.id] = n;
        $(c.id).dataset.points = String(n);
      }
    });
  }

  // ---- the panels -----------------------------------------------------------------------------

  function showStatus(run) {
    const info = (run && run.info) || {};
    const status = run && run.status;
    $('run-id').textContent = run ? run.id : '–';
    $('bench').textContent = info.bench || (status && status.bench) || '–';
    $('scenario').textContent = info.scenario || (status && status.scenario) || '–';
    const runState = $('run-state');
    if (!run) {
      runState.textContent = 'no run';
      runState.className = 'muted';
    } else if (run.state === 'lost') {
      runState.textContent = 'no run (the daemon stopped without a verdict)';
      runState.className = 'bad';
    } else if (run.state === 'ended' && run.acceptance) {
      runState.textContent = 'ended: ' + verdictText(run.acceptance.passed, notJudgedOf(run.acceptance.checks));
      runState.className = run.acceptance.passed ? 'good' : 'bad';
    } else {
      runState.textContent = run.state;
      runState.className = run.state === 'live' ? 'good' : '';
    }
    const phases = state.phasesSeen;
    $('phase').textContent = phases.length ? phases[phases.length - 1] : status ? status.phase : '–';
    $('cycle').textContent = status ? status.cycle + ' / ' + status.cycles : '–';
    $('elapsed').textContent = status ? fmt(status.run_time_s, 2) + ' s' : '–';
    $('progress').value = status ? status.progress : 0;
    for (const [key, prefix] of [['wakeup_latency', 'wakeup'], ['compute_time', 'compute']]) {
      const l = status && status[key];
      $(prefix + '-p50').textContent = l ? fmt(l.p50_us) : '–';
      $(prefix + '-p99').textContent = l ? fmt(l.p99_us) : '–';
      $(prefix + '-p999').textContent = l ? fmt(l.p999_us) : '–';
      $(prefix + '-max').textContent = l ? fmt(l.max_us) : '–';
    }
    $('overruns').textContent = status ? String(status.overruns) : '–';
  }

  // The daemon's phases in their order: the page only moves forward (RunStatus, twice a second, may
  // come after the JointState that began the next phase).
  const PHASES = ['connect', 'configure', 'home', 'enable', 'ramp', 'load', 'gait', 'rest', 'disable', 'report', 'done'];
  function notePhase(phase) {
    const last = state.phasesSeen[state.phasesSeen.length - 1];
    if (!phase || last === phase) return;
    if (last && PHASES.indexOf(phase) >= 0 && PHASES.indexOf(phase) < PHASES.indexOf(last)) return;
    state.phasesSeen.push(phase);
    $('phase').textContent = phase;
  }

  function eventItem(e) {
    const li = document.createElement('li');
    li.className = 'event ' + e.severity;
    li.textContent = fmt(e.time_s, 3) + ' s  ' + e.severity + '  ' + e.source + ': ' + e.text;
    return li;
  }

  function showEvents(events) {
    const list = $('events');
    list.replaceChildren(...events.map(eventItem));
    list.scrollTop = list.scrollHeight;
  }

  function showVerdict(acceptance) {
    const verdict = $('verdict');
    const body = $('checks').tBodies[0];
    if (!acceptance) {
      verdict.textContent = '–';
      verdict.className = 'muted';
      body.replaceChildren();
      return;
    }
    verdict.textContent = verdictText(acceptance.passed, notJudgedOf(acceptance.checks));
    verdict.className = acceptance.passed ? 'pass' : 'fail';
    body.replaceChildren(...acceptance.checks.map((c) => {
      const tr = document.createElement('tr');
      const s = checkState(c);
      tr.className = s === 'not_judged' ? 'not-judged' : s;
      const unit = c.unit ? ' ' + c.unit : '';
      // A check not judged measured nothing: no number (the 0 it carries means nothing).
      const measured = s === 'not_judged' ? '–' : fmt(c.measured, 4) + unit;
      const mark = s === 'passed' ? '✓' : s === 'failed' ? '✗' : 'not judged';
      for (const text of [c.name, measured, fmt(c.limit, 4) + unit, mark]) {
        const td = document.createElement('td');
        td.textContent = text;
        tr.appendChild(td);
      }
      return tr;
    }));
  }

  function showFiles(folder, files) {
    const box = $('files');
    box.hidden = !files;
    if (!files) return;
    box.replaceChildren(...files.map((f) => {
      const a = document.createElement('a');
      a.href = withToken('runs/' + encodeURIComponent(folder) + '/' + encodeURIComponent(f));
      a.textContent = f;
      return a;
    }));
  }

  // ---- live runs ------------------------------------------------------------------------------

  // A bench service's events between runs come under the run id serve-BENCH: not a run to follow.
  function newestLiveRun() {
    let newest = null;
    for (const run of state.runs.values()) {
      if (run.state === 'live' && !window.legbenchBenches.isBenchEvents(run.id)) newest = run;
    }
    return newest;
  }

  function showRun(run) {
    state.shown = run ? run.id : null;
    state.phasesSeen = [];
    clearCharts();
    showStatus(run);
    showEvents(run ? run.events : []);
    showVerdict(run ? run.acceptance : null);
    showFiles(null, null);
    if (!run) return;
    if (run.phase) notePhase(run.phase);
    if (run.status) notePhase(run.status.phase);
    if (run.acceptance) notePhase('done');
    for (const stream of ['joints', 'contact']) {
      if (run.points[stream].length) addPoints(stream, run.names[stream] || [], run.points[stream], true);
    }
    listLiveRuns();
  }

  // In live mode the page follows the newest live run; it stays on a finished one until another starts.
  function follow() {
    if (state.mode !== 'live') return;
    const live = newestLiveRun();
    if (live && live.id !== state.shown) showRun(live);
    else if (!state.shown) {
      const runs = [...state.runs.values()].filter((r) => !window.legbenchBenches.isBenchEvents(r.id));
      if (runs.length) showRun(runs.pop());
    }
  }

  function listLiveRuns() {
    const list = $('live-runs');
    const runs = [...state.runs.values()].reverse();
    if (!runs.length) {
      list.replaceChildren(Object.assign(document.createElement('li'), { className: 'muted', textContent: 'none yet' }));
      return;
    }
    list.replaceChildren(...runs.map((run) => {
      const li = document.createElement('li');
      const a = document.createElement('a');
      a.textContent = (run.info.scenario || run.id) + ' (' + run.state + ')';
      a.title = run.id + (run.info.bench ? ' on ' + run.info.bench : '');
      if (state.mode === 'live' && run.id === state.shown) a.className = 'selected';
      a.onclick = () => { state.mode = 'live'; $('view-title').textContent = 'live'; showRun(run); };
      li.appendChild(a);
      return li;
    }));
  }

  function runFor(id) {
    let run = state.runs.get(id);
    if (!run) {
      run = { id, info: {}, status: null, events: [], acceptance: null, state: 'live',
              points: { joints: [], contact: [] }, names: {} };
      state.runs.set(id, run);
    }
    return run;
  }

  function onMessage(m) {
    state.messages++;
    if (m.type === 'hello') {
      state.runs.clear();
      state.shown = null;
      if (state.mode === 'live') showRun(null);
      window.legbenchBenches.reset();
      return;
    }
    if (m.type === 'bench' || m.type === 'reply') {
      window.legbenchBenches.take(m);
      return;
    }
    if (m.type === 'client') {
      state.drops = m.drops;
      state.daemons = m.daemons;
      $('drops').textContent = 'dropped: ' + m.drops;
      $('drops').className = m.drops ? 'bad' : '';
      $('daemons').textContent = 'daemons: ' + m.daemons;
      return;
    }
    const run = runFor(m.run);
    const shown = state.mode === 'live' && run.id === state.shown;
    switch (m.type) {
      case 'run':
        for (const key of ['bench', 'scenario', 'lockstep', 'period_s', 'legbench_version']) {
          if (m[key] !== undefined) run.info[key] = m[key];
        }
        run.state = m.state;
        run.names = m.streams || run.names;
        listLiveRuns();
        follow();
        if (state.mode === 'live' && run.id === state.shown) showStatus(run);
        break;
      case 'status':
        run.status = m;
        if (shown) { showStatus(run); notePhase(m.phase); }
        break;
      case 'phase':
        run.phase = m.phase;
        if (shown) notePhase(m.phase);
        break;
      case 'series': {
        const kept = run.points[m.stream] || (run.points[m.stream] = []);
        kept.push(...m.points);
        if (kept.length > KEPT_POINTS) kept.splice(0, kept.length - KEPT_POINTS);
        if (shown) addPoints(m.stream, run.names[m.stream] || [], m.points, true);
        break;
      }
      case 'event':
        run.events.push(m);
        if (shown) {
          const list = $('events');
          list.appendChild(eventItem(m));
          list.scrollTop = list.scrollHeight;
        }
        break;
      case 'acceptance':
        run.acceptance = m;
        if (shown) { notePhase('done'); showVerdict(m); showStatus(run); }
        setTimeout(listPastRuns, 3000);  // the daemon writes the run's folder after its verdict
        break;
    }
  }

  let retryMs = 500;
  function connect() {
    const url = new URL(withToken('ws'), location.href);
    url.protocol = location.protocol === 'https:' ? 'wss:' : 'ws:';
    const ws = new WebSocket(url);
    ws.onopen = () => {
      state.connected = true;
      retryMs = 500;
      $('connection').textContent = 'connected';
      $('connection').className = 'good';
    };
    ws.onmessage = (event) => onMessage(JSON.parse(event.data));
    ws.onclose = () => {
      state.connected = false;
      $('connection').textContent = 'dashboard unreachable, reconnecting…';
      $('connection').className = 'bad';
      setTimeout(connect, retryMs);
      retryMs = Math.min(retryMs * 2, 5000);
    };
  }

  // ---- past runs ------------------------------------------------------------------------------

  async function fetchJson(url) {
    const response = await fetch(withToken(url));
    if (!response.ok) throw new Error(url + ': ' + response.status + ' ' + (await response.text()));
    return response.json();
  }

  async function listPastRuns() {
    const list = $('past-runs');
    try {
      const runs = await fetchJson('api/runs');
      if (!runs.length) {
        list.replaceChildren(Object.assign(document.createElement('li'), { className: 'muted', textContent: 'none' }));
        return;
      }
      list.replaceChildren(...runs.map((r) => {
        const li = document.createElement('li');
        const a = document.createElement('a');
        a.href = '#past=' + encodeURIComponent(r.folder);
        a.dataset.folder = r.folder;
        const verdict = r.error ? '?' : r.stop ? 'STOP ' + r.stop : verdictText(r.passed, r.not_judged || 0);
        a.textContent = r.folder + ' ';
        const v = document.createElement('span');
        v.textContent = verdict;
        v.className = r.passed && !r.stop ? 'good' : 'bad';
        a.appendChild(v);
        if (state.mode === 'past' && state.past && state.past.folder === r.folder) a.className = 'selected';
        li.appendChild(a);
        return li;
      }));
    } catch (error) {
      list.replaceChildren(Object.assign(document.createElement('li'), { className: 'bad', textContent: String(error) }));
    }
  }

  async function showPastRun(folder) {
    state.mode = 'past';
    $('view-title').textContent = 'past run ' + folder;
    state.phasesSeen = [];
    clearCharts();
    let run;
    try {
      run = await fetchJson('api/runs/' + encodeURIComponent(folder));
    } catch (error) {
      $('run-state').textContent = String(error);
      $('run-state').className = 'bad';
      return;
    }
    state.past = run;
    const s = run.summary || {};
    const checks = (s.verdict && s.verdict.checks) || [];
    const stopped = s.stop && s.stop.reason;
    showStatus({ id: s.run_id || folder, state: stopped ? 'safe stop: ' + s.stop.detail : 'finished',
                 info: { bench: s.bench, scenario: s.scenario && s.scenario.name },
                 status: { phase: stopped ? 'stopped' : 'done', cycle: s.cycles, cycles: s.cycles, progress: 1,
                           run_time_s: s.run_time_s, overruns: s.loop ? s.loop.overruns : undefined,
                           wakeup_latency: s.loop && s.loop.wakeup_latency, compute_time: s.loop && s.loop.compute_time } });
    showEvents(run.events.map((e) => ({ time_s: e.time_s, severity: e.severity, source: e.source, text: e.text })));
    showVerdict(s.verdict ? { passed: s.verdict.passed && !stopped, checks } : null);
    showFiles(folder, run.files);
    for (const stream of ['joints', 'contact']) {
      const st = run.streams[stream];
      if (st) addPoints(stream, st.names, st.points, false);
    }
    listPastRuns();
  }

  function route() {
    const match = /^#past=(.+)$/.exec(location.hash);
    if (match) {
      // A hand-typed hash may not be valid percent-encoding: then it is taken as it is.
      let folder = match[1];
      try { folder = decodeURIComponent(folder); } catch (error) { /* as typed */ }
      showPastRun(folder);
    } else {
      state.mode = 'live';
      $('view-title').textContent = 'live';
      showRun(state.shown ? state.runs.get(state.shown) : newestLiveRun());
      follow();
    }
  }

  window.legbenchBenches.start(state, withToken);  // before route(): it takes #operator= out of the address
  $('live-button').onclick = () => { location.hash = ''; route(); };
  window.addEventListener('hashchange', route);

  if (typeof Chart === 'undefined') {
    $('connection').textContent = 'Chart.js did not load (apt-get install libjs-chart.js)';
    return;
  }
  buildCharts();
  connect();
  listPastRuns();
  setInterval(listPastRuns, 10000);
  route();
})();
