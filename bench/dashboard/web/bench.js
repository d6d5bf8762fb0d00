// legbench dashboard page, the benches: a panel per bench from its BenchStatus (`legbench serve`), the
// requests the service answered, and — with the operator token — the Run form and the Cancel and Arm
// buttons (POST /api/run, /api/cancel, /api/arm; bench/dashboard/dashboard_server.h). dashboard.js
// hands it the feed's "bench" and "reply" messages (bench/dashboard/bench_json.h).
'use strict';

window.legbenchBenches = (function () {
  const OPERATOR_KEY = 'legbench-operator';
  const STALE_S = 5;  // BenchStatus comes at 1 Hz: a bench not heard for this long is shown as such

  let withToken = (url) => url;
  let state = null;  // window.legbench: benches, requests, operator, lastRequest, actionError
  const $ = (id) => document.getElementById(id);
  const el = (tag, props = {}, children = []) => {
    const e = Object.assign(document.createElement(tag), props);
    e.append(...children);
    return e;
  };
  const fmt = (v, digits) => (typeof v === 'number' && isFinite(v) ? v.toFixed(digits) : '–');

  // The operator token comes in the page's address after '#operator=' (never sent to a server, kept
  // out of the history) and stays for this tab only.
  function takeOperatorToken() {
    const match = /^#operator=(.+)$/.exec(location.hash);
    if (match) {
      sessionStorage.setItem(OPERATOR_KEY, decodeURIComponent(match[1]));
      history.replaceState(null, '', location.pathname + location.search);
    }
    return sessionStorage.getItem(OPERATOR_KEY);
  }
  let operatorToken = null;

  // ---- the bench panels -----------------------------------------------------------------------

  function benchState(b) {
    if (b.state === 'running') return { text: 'running ' + (b.run || ''), css: 'good' };
    if (b.state === 'fault') return { text: 'fault: ' + (b.detail || 'unknown'), css: 'bad' };
    if (b.state === 'idle') return { text: 'idle', css: '' };
    return { text: b.state + (b.detail ? ': ' + b.detail : ''), css: 'warning' };
  }

  function drivesTable(b) {
    const head = el('tr', {}, ['joint', 'node', 'NMT', 'CiA 402', 'temp °C', 'heartbeat age s', 'last EMCY']
      .map((t) => el('th', { textContent: t })));
    const rows = b.drives.map((d) => {
      const emcy = d.emcy_code ? d.emcy_code.toString(16).toUpperCase().padStart(4, '0') + 'h ' + d.emcy : '–';
      const tr = el('tr', { className: 'drive' }, [
        el('td', { textContent: d.joint }), el('td', { textContent: String(d.node) }),
        el('td', { className: 'nmt', textContent: d.seen ? d.nmt : 'not seen' }),
        el('td', { className: 'cia402', textContent: d.cia402 || '–' }),
        el('td', { textContent: fmt(d.temperature_C, 1) }), el('td', { textContent: fmt(d.heartbeat_age_s, 2) }),
        el('td', { className: d.emcy_code ? 'warning' : 'muted', textContent: emcy })]);
      tr.dataset.joint = d.joint;
      if (!d.seen || /fault/i.test(d.cia402)) tr.className += ' fault';
      return tr;
    });
    return el('table', { className: 'drives' }, [el('thead', {}, [head]), el('tbody', {}, rows)]);
  }

  function queueList(b) {
    if (!b.queue.length) return el('p', { className: 'queue muted', textContent: 'queue: empty' });
    return el('ol', { className: 'queue' }, b.queue.map((q) => {
      const li = el('li', { textContent: q.scenario + ' — ' + q.requester + ' (' + q.request + ')' });
      li.dataset.request = q.request;
      if (state.operator === 'ready') li.append(' ', actionButton('Cancel', 'cancel', q.request));
      return li;
    }));
  }

  function benchPanel(b) {
    const s = benchState(b);
    const stateSpan = el('span', { className: 'bench-state ' + s.css, textContent: s.text });
    const bus = b.bus + ' (' + (b.bus_state || '–') + ', load ' + fmt(b.bus_load * 100, 0) + ' %)';
    const section = el('section', { className: 'panel bench' }, [
      el('h2', {}, ['Bench ', el('span', { className: 'bench-name', textContent: b.bench }), ' ', stateSpan,
        b.insecure ? el('span', { className: 'warning', textContent: ' insecure' }) : '',
        el('span', { className: 'bench-heard muted' })]),
      el('div', {}, [el('span', { className: 'label', textContent: 'bus' }), ' ', el('span', { className: 'bus', textContent: bus }),
        el('span', { className: 'label', textContent: 'runs done' }), ' ', String(b.runs_done)]),
      drivesTable(b),
      el('h2', { textContent: 'Queue' }), queueList(b)]);
    section.dataset.bench = b.bench;
    return section;
  }

  function showBenches() {
    const benches = [...state.benches.values()];
    $('benches').replaceChildren(...benches.map(benchPanel));
    $('benches').hidden = !benches.length;
    markStale();
  }

  function markStale() {
    for (const section of document.querySelectorAll('#benches section.bench')) {
      const b = state.benches.get(section.dataset.bench);
      const age = b ? (Date.now() - b.heardAt) / 1000 : Infinity;
      section.classList.toggle('stale', age > STALE_S);
      section.querySelector('.bench-heard').textContent = age > STALE_S ? ' (not heard for ' + fmt(age, 0) + ' s)' : '';
    }
  }

  // ---- the requests and their replies ---------------------------------------------------------

  function requestFor(id) {
    let r = state.requests.get(id);
    if (!r) state.requests.set(id, r = { id, scenario: null, kind: null, reason: '', run: '', verdict: '', queue_position: 0 });
    return r;
  }

  function replyText(r) {
    switch (r.kind) {
      case 'accepted': return 'accepted, queue position ' + r.queue_position;
      case 'refused': return 'refused: ' + r.reason;
      case 'started': return 'started: ' + r.run;
      case 'finished': return 'finished: ' + r.verdict;
      default: return 'sent';
    }
  }

  function showRequests() {
    const requests = [...state.requests.values()].reverse();
    $('requests-panel').hidden = !requests.length && state.operator !== 'ready';
    $('requests').replaceChildren(...requests.map((r) => {
      const css = r.kind === 'refused' ? 'bad' : r.kind === 'finished' ? (/^PASS/.test(r.verdict) ? 'good' : 'bad') : '';
      const li = el('li', {}, [el('span', { className: 'request-id', textContent: r.id }), ' ',
        r.scenario ? r.scenario + ' ' : '', el('span', { className: 'reply ' + css, textContent: replyText(r) })]);
      li.dataset.request = r.id;
      li.dataset.kind = r.kind || 'sent';
      if (state.operator === 'ready' && (r.kind === 'accepted' || r.kind === 'started' || r.kind === null)) {
        li.append(' ', actionButton('Cancel', 'cancel', r.id), ' ', actionButton('Arm', 'arm', r.id));
      }
      if (r.error) li.append(' ', el('span', { className: 'bad action-error', textContent: r.error }));
      return li;
    }));
  }

  // ---- the operator's actions -----------------------------------------------------------------

  async function post(route, body) {
    const response = await fetch(withToken('api/' + route), {
      method: 'POST',
      headers: { 'Content-Type': 'application/json', 'X-Legbench-Operator': operatorToken },
      body: JSON.stringify(body),
    });
    let answer = {};
    try { answer = await response.json(); } catch (error) { /* not JSON: the status says it */ }
    return { status: response.status, answer };
  }

  function actionButton(label, route, requestId) {
    const button = el('button', { type: 'button', className: route + '-button', textContent: label });
    button.dataset.request = requestId;
    button.onclick = async () => {
      button.disabled = true;
      const { status, answer } = await post(route, { request: requestId });
      const r = requestFor(requestId);
      r.error = status === 202 ? '' : label + ': ' + (answer.error || 'HTTP ' + status);
      state.actionError = r.error;
      showRequests();
    };
    return button;
  }

  async function startRun(event) {
    event.preventDefault();
    const body = { scenario: $('run-scenario').value, lockstep: $('run-lockstep').checked,
                   cycles: Number($('run-cycles').value || 0) };
    $('run-error').textContent = '';
    const { status, answer } = await post('run', body);
    if (status !== 202) {
      state.actionError = answer.error || 'HTTP ' + status;
      $('run-error').textContent = 'not sent: ' + state.actionError;
      return;
    }
    const r = requestFor(answer.request);
    r.scenario = answer.scenario;
    state.lastRequest = answer.request;
    showRequests();
  }

  // The Run form exists only once the server has taken the operator token: without it the page has
  // nothing to act with.
  async function showOperator() {
    if (!operatorToken) return;
    const response = await fetch(withToken('api/operator'), { headers: { 'X-Legbench-Operator': operatorToken } });
    const answer = await response.json().catch(() => ({}));
    if (!response.ok) {
      state.operator = 'refused';
      $('operator-note').textContent = 'operator actions refused: ' + (answer.error || 'HTTP ' + response.status);
      return;
    }
    state.operator = 'ready';
    const options = answer.scenarios.map((name) => el('option', { value: name, textContent: name }));
    const form = el('form', { id: 'run-form' }, [
      el('label', {}, ['scenario ', el('select', { id: 'run-scenario' }, options)]), ' ',
      el('label', {}, [el('input', { id: 'run-lockstep', type: 'checkbox', checked: true }), ' lockstep']), ' ',
      el('label', {}, ['cycles ', el('input', { id: 'run-cycles', type: 'number', min: 0, max: 10000, value: 2 })]), ' ',
      el('button', { id: 'run-submit', type: 'submit', textContent: 'Run' }), ' ',
      el('span', { id: 'run-error', className: 'bad' })]);
    form.onsubmit = startRun;
    $('operator').replaceChildren(el('h2', { textContent: 'Run on the bench' }), form,
      el('p', { className: 'muted', textContent: 'as ' + answer.requester + (answer.arm ? '' : '; arming is not available on this bench') }));
    $('operator').hidden = false;
    showBenches();
    showRequests();
  }

  return {
    // Before the page routes on its address: takes the operator token out of it.
    start(page, tokenUrl) {
      state = page;
      withToken = tokenUrl;
      Object.assign(state, { benches: new Map(), requests: new Map(), operator: 'none', lastRequest: null, actionError: '' });
      operatorToken = takeOperatorToken();
      setInterval(markStale, 1000);
      showOperator();
    },
    // The feed starts again (hello): what it sends next is the whole picture.
    reset() {
      state.benches.clear();
      showBenches();
    },
    // The run id of a bench's own events (legbench serve writes them as serve-BENCH; docs/service.md).
    isBenchEvents(runId) {
      for (const bench of state.benches.keys()) if (runId === 'serve-' + bench) return true;
      return false;
    },
    take(m) {
      if (m.type === 'bench') {
        state.benches.set(m.bench, Object.assign(m, { heardAt: Date.now() }));
        showBenches();
      } else if (m.type === 'reply') {
        const r = requestFor(m.request);
        for (const key of ['kind', 'reason', 'run', 'verdict', 'queue_position', 'exit_code']) r[key] = m[key];
        showRequests();
      }
    },
  };
})();
