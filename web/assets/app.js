// mwd-web's page: the rig-floor display. Plain ES2020, no modules, no
// external resources. It reads the WebSocket of docs/mwd-web.md (WEB, STATE,
// SURVEY_TABLE, then mwdd's display lines) and draws the toolface dial, the
// big numbers, sweep and fit, QC, the survey table and the alarms.
(function () {
  'use strict';

  // ---------------------------------------------------------------- helpers
  const $ = (id) => document.getElementById(id);
  const SVGNS = 'http://www.w3.org/2000/svg';

  function el(tag, attrs, parent, text) {
    const e = document.createElement(tag);
    if (attrs) for (const k in attrs) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    if (parent) parent.appendChild(e);
    return e;
  }
  function sv(tag, attrs, parent, text) {
    const e = document.createElementNS(SVGNS, tag);
    if (attrs) for (const k in attrs) e.setAttribute(k, attrs[k]);
    if (text !== undefined) e.textContent = text;
    if (parent) parent.appendChild(e);
    return e;
  }
  const isNum = (v) => typeof v === 'number' && Number.isFinite(v);
  const isObj = (v) => v !== null && typeof v === 'object' && !Array.isArray(v);
  function fmt(v, d) { return isNum(v) ? v.toFixed(d) : '—'; }
  function fmtSigned(v, d) { return isNum(v) ? (v >= 0 ? '+' : '−') + Math.abs(v).toFixed(d) : '—'; }
  function mod360(a) { return ((a % 360) + 360) % 360; }
  function fmtAngle(v, d) {
    if (!isNum(v)) return '—';
    let s = mod360(v).toFixed(d);
    if (parseFloat(s) >= 360) s = (0).toFixed(d);
    return s;
  }
  function wrap180(a) { const m = mod360(a); return m > 180 ? m - 360 : m; }
  function polar(r, deg) {
    const t = deg * Math.PI / 180;
    return [r * Math.sin(t), -r * Math.cos(t)];
  }
  function p2(x) { return x.toFixed(2); }
  function annulusPath(r0, r1, a0, a1) {
    const [x0, y0] = polar(r1, a0), [x1, y1] = polar(r1, a1);
    const [x2, y2] = polar(r0, a1), [x3, y3] = polar(r0, a0);
    const large = (a1 - a0) % 360 > 180 ? 1 : 0;
    if (r0 <= 0) {
      return `M0 0 L${p2(x0)} ${p2(y0)} A${r1} ${r1} 0 ${large} 1 ${p2(x1)} ${p2(y1)} Z`;
    }
    return `M${p2(x0)} ${p2(y0)} A${r1} ${r1} 0 ${large} 1 ${p2(x1)} ${p2(y1)} ` +
      `L${p2(x2)} ${p2(y2)} A${r0} ${r0} 0 ${large} 0 ${p2(x3)} ${p2(y3)} Z`;
  }
  function ageText(ms) {
    if (!isNum(ms)) return '';
    const s = ms / 1000;
    if (s < 10) return s.toFixed(1) + ' s ago';
    if (s < 120) return Math.round(s) + ' s ago';
    if (s < 7200) return Math.round(s / 60) + ' min ago';
    return Math.round(s / 3600) + ' h ago';
  }

  const store = {
    get(k, d) {
      try { const v = window.localStorage.getItem(k); return v === null ? d : v; } catch (_) { return d; }
    },
    set(k, v) { try { window.localStorage.setItem(k, v); } catch (_) { /* private mode */ } },
    del(k) { try { window.localStorage.removeItem(k); } catch (_) { /* private mode */ } },
  };

  // ------------------------------------------------------------ diagnostics
  const diagItems = [];
  function diag(where, err) {
    const text = where + ': ' + (err && err.message ? err.message : String(err));
    const last = diagItems[diagItems.length - 1];
    if (last && last.text === text) last.count++;
    else diagItems.push({ text, count: 1, at: new Date() });
    while (diagItems.length > 8) diagItems.shift();
    try {
      const list = $('diag-list');
      list.textContent = '';
      let n = 0;
      for (const d of diagItems) {
        n += d.count;
        el('li', null, list, d.at.toISOString().slice(11, 19) + ' ' + d.text + (d.count > 1 ? ` (×${d.count})` : ''));
      }
      $('diag-summary').textContent = `⚠ ${n} page error${n === 1 ? '' : 's'}: ${text}`;
      $('diagnostics').hidden = false;
    } catch (_) { /* nothing more we can do */ }
  }
  function guard(where, fn) {
    return function (...a) {
      try { return fn.apply(this, a); } catch (e) { diag(where, e); return undefined; }
    };
  }

  // ------------------------------------------------------------------ state
  const DEFAULTS = { tfSwitch: 5.0, aziMin: 0.5, validMs: 1000, gLimit: 0.003, bLimit: 300, dipLimit: 0.25 };
  const S = {
    web: null,          // the WEB message of this connection
    settings: null,     // STATE settings (kept across reconnects until replaced)
    status: null,       // latest STATUS
    fit: null,          // latest FIT line (accepted or refused)
    fitAt: null,        // performance.now() of a live FIT, null when it came in STATE
    applied: null,      // latest accepted FIT: the polynomial in force
    vector: null,       // latest VECTOR line
    sweep: null,        // latest SWEEP line
    survey: null,       // latest valid SURVEY
    surveyAt: null,     // its receipt time (performance.now())
    rejected: null,     // latest rejected frame's reason
    rejectedAt: null,
    history: [],        // toolface history, oldest first: {angle, kind}
    table: null,        // latest SURVEY_TABLE
    ws: null,
    open: false,
    backoff: 500,
    retryAt: null,
    everConnected: false,
    nextId: 1,
    pending: new Map(), // command id -> {kind, at, text, md}
    awaitStation: null, // an accepted survey command whose STATION has not come yet: {md, at, text}
    earlyStation: null, // a command-triggered STATION that came before its COMMAND_RESULT: {m, at}
  };

  function cfg() {
    const st = isObj(S.settings) ? S.settings : {};
    const qc = isObj(st.qc) ? st.qc : {};
    const ref = isObj(st.reference) ? st.reference : null;
    const vref = S.vector && isObj(S.vector.reference) ? S.vector.reference : null;
    const pick = (v, d) => (isNum(v) ? v : d);
    return {
      tfSwitch: pick(st.toolface_switch_inc_deg, DEFAULTS.tfSwitch),
      aziMin: pick(st.azimuth_min_inc_deg, DEFAULTS.aziMin),
      validMs: pick(st.data_valid_ms, DEFAULTS.validMs),
      gLimit: pick(qc.g_limit, DEFAULTS.gLimit),
      bLimit: pick(qc.b_limit_nt, DEFAULTS.bLimit),
      dipLimit: pick(qc.dip_limit_deg, DEFAULTS.dipLimit),
      gRef: pick(qc.g_reference, 1.0),
      refTotal: ref && isNum(ref.total_nt) ? ref.total_nt : (vref && isNum(vref.total) ? vref.total : null),
      refDip: ref && isNum(ref.dip_deg) ? ref.dip_deg : (vref && isNum(vref.dip) ? vref.dip : null),
      refFrom: ref ? 'settings' : (vref ? 'VECTOR' : null),
      declination: pick(ref && ref.declination_deg, pick(st.declination_deg, null)),
      convergence: pick(ref && ref.grid_convergence_deg, pick(st.grid_convergence_deg, null)),
    };
  }
  const north = () => (S.web && S.web.north === 'grid' ? 'grid' : 'true');
  const webUnits = () => (S.web && S.web.units === 'ft' ? 'ft' : 'm');
  const historyLength = () => {
    const n = S.web && Number.isInteger(S.web.toolface_history) ? S.web.toolface_history : 10;
    return Math.max(1, Math.min(n, 60));
  };
  function surveyAge() { return S.surveyAt === null ? null : performance.now() - S.surveyAt; }
  function dataStale() { const a = surveyAge(); return a === null || a > cfg().validMs; }

  // ------------------------------------------------------------------ theme
  function applyTheme(t) {
    document.documentElement.setAttribute('data-theme', t);
    $('theme-toggle').textContent = t === 'night' ? 'Day' : 'Night';
    $('theme-toggle').setAttribute('aria-label', t === 'night' ? 'switch to day theme' : 'switch to night theme');
  }
  function initTheme() {
    let t = store.get('mwd.theme', null);
    if (t !== 'day' && t !== 'night') {
      t = window.matchMedia && window.matchMedia('(prefers-color-scheme: dark)').matches ? 'night' : 'day';
    }
    applyTheme(t);
    $('theme-toggle').addEventListener('click', guard('theme', () => {
      const next = document.documentElement.getAttribute('data-theme') === 'night' ? 'day' : 'night';
      store.set('mwd.theme', next);
      applyTheme(next);
    }));
  }

  // ----------------------------------------------------------------- target
  const target = { enabled: false, center: 0, half: 15 };
  function loadTarget() {
    try {
      const t = JSON.parse(store.get('mwd.target', 'null'));
      if (isObj(t)) {
        target.enabled = !!t.enabled;
        if (isNum(t.center)) target.center = mod360(t.center);
        if (isNum(t.half)) target.half = Math.min(180, Math.max(0.5, t.half));
      }
    } catch (_) { /* keep defaults */ }
  }
  function saveTarget() { store.set('mwd.target', JSON.stringify(target)); }
  function initTarget() {
    loadTarget();
    const en = $('target-enabled'), c = $('target-center'), h = $('target-half');
    en.checked = target.enabled; c.value = String(target.center); h.value = String(target.half);
    const upd = guard('target', () => {
      target.enabled = en.checked;
      const cv = parseFloat(c.value), hv = parseFloat(h.value);
      if (isNum(cv)) target.center = mod360(cv);
      if (isNum(hv) && hv > 0) target.half = Math.min(180, hv);
      saveTarget();
      drawTarget();
      updateTfText();
    });
    en.addEventListener('change', upd); c.addEventListener('input', upd); h.addEventListener('input', upd);
    const panel = $('target-panel'), btn = $('target-toggle');
    const toggle = guard('target', (show) => {
      panel.hidden = !show;
      btn.setAttribute('aria-expanded', String(show));
    });
    btn.addEventListener('click', () => toggle(panel.hidden));
    $('target-close').addEventListener('click', () => toggle(false));
  }

  // ------------------------------------------------------------------- dial
  // The labels (HS, R, LS, L and every 30°) are outside the face, beyond
  // the hollow mark, so that neither the pointer nor a dot covers them; the
  // pointer is a needle up to the inner side of the newest dot's ring and
  // an arrowhead on the rim, with the newest dot readable between the two.
  const DIAL = { R: 190, tickIn: 172, ringIn: 58, ringOut: 146, needle: 130, head: 160 };
  const dial = {};
  function buildDial() {
    const s = $('tf-dial');
    s.textContent = '';
    sv('circle', { class: 'dial-face', r: DIAL.R, cx: 0, cy: 0 }, s);
    dial.target = sv('path', { id: 'tf-target', class: 'tf-target', d: '' }, s);
    for (let a = 0; a < 360; a += 5) {
      const long = a % 30 === 0;
      const [x0, y0] = polar(long ? DIAL.tickIn - 8 : DIAL.tickIn, a), [x1, y1] = polar(DIAL.R, a);
      sv('line', { class: long ? 'tick major' : 'tick', x1: p2(x0), y1: p2(y0), x2: p2(x1), y2: p2(y1) }, s);
    }
    const names = { 0: 'HS', 90: 'R', 180: 'LS', 270: 'L' };
    for (let a = 0; a < 360; a += 30) {
      // each label's centre far enough out that its inner edge clears the
      // hollow mark's outer end (R + 16) at any angle
      const text = a % 90 === 0 ? names[a] : String(a);
      const font = a % 90 === 0 ? 24 : 17;
      const t_ = a * Math.PI / 180;
      const extent = Math.abs(Math.sin(t_)) * 0.33 * font * text.length + Math.abs(Math.cos(t_)) * 0.38 * font;
      const [x, y] = polar(DIAL.R + 20 + extent, a);
      const t = sv('text', { class: a % 90 === 0 ? 'dial-label major' : 'dial-label', x: p2(x), y: p2(y), 'text-anchor': 'middle', 'dominant-baseline': 'central' }, s, text);
      if (a % 90 === 0) t.setAttribute('data-deg', String(a));
    }
    dial.rings = sv('g', { class: 'tf-rings' }, s);
    dial.other = sv('g', { id: 'tf-other-marker', class: 'tf-other', visibility: 'hidden' }, s);
    sv('path', { d: `M0 ${-DIAL.R + 2} L-11 ${-DIAL.R - 16} L11 ${-DIAL.R - 16} Z` }, dial.other);
    dial.pointer = sv('g', { id: 'tf-pointer', class: 'tf-pointer', visibility: 'hidden' }, s);
    sv('line', { x1: 0, y1: 0, x2: 0, y2: -DIAL.needle }, dial.pointer);
    sv('path', { d: `M0 ${-DIAL.R + 1} L-13 ${-DIAL.head} L13 ${-DIAL.head} Z` }, dial.pointer);
    dial.dots = sv('g', { id: 'tf-dots', class: 'tf-dots' }, s);
    sv('circle', { class: 'hub', r: 44, cx: 0, cy: 0 }, s);
    dial.centre = sv('text', { id: 'tf-centre', class: 'tf-centre', x: 0, y: -4, 'text-anchor': 'middle', 'dominant-baseline': 'central' }, s, '—');
    dial.centreKind = sv('text', { class: 'tf-centre-kind', x: 0, y: 26, 'text-anchor': 'middle', 'dominant-baseline': 'central' }, s, '');
    dial.ringCount = -1;
    drawRings();
    drawTarget();
  }
  function ringRadius(i, n) {
    if (n <= 1) return DIAL.ringOut;
    return DIAL.ringIn + (DIAL.ringOut - DIAL.ringIn) * i / (n - 1);
  }
  function drawRings() {
    const n = historyLength();
    if (dial.ringCount === n) return;
    dial.ringCount = n;
    dial.rings.textContent = '';
    for (let i = 0; i < n; i++) sv('circle', { class: 'tf-ring', r: p2(ringRadius(i, n)), cx: 0, cy: 0 }, dial.rings);
  }
  function drawTarget() {
    if (!dial.target) return;
    if (!target.enabled) {
      dial.target.setAttribute('d', '');
      dial.target.setAttribute('visibility', 'hidden');
      dial.target.removeAttribute('data-center');
      dial.target.removeAttribute('data-half-width');
      return;
    }
    const h = Math.min(target.half, 179.9);
    dial.target.setAttribute('d', annulusPath(DIAL.ringIn - 12, DIAL.tickIn, target.center - h, target.center + h));
    dial.target.setAttribute('visibility', 'visible');
    dial.target.setAttribute('data-center', String(target.center));
    dial.target.setAttribute('data-half-width', String(target.half));
  }
  function drawHistory() {
    drawRings();
    const n = historyLength();
    const h = S.history.slice(-n);
    const g = dial.dots;
    // the dots are updated in place (stable elements), oldest first in the DOM
    while (g.childNodes.length > h.length) g.removeChild(g.lastChild);
    while (g.childNodes.length < h.length) sv('circle', { class: 'tf-dot' }, g);
    const off = n - h.length; // the newest is always on the outermost ring
    h.forEach((p, i) => {
      const r = ringRadius(off + i, n);
      const [x, y] = polar(r, p.angle);
      const newest = i === h.length - 1;
      const age = (h.length - 1 - i) / Math.max(1, n - 1);
      const c = g.childNodes[i];
      c.setAttribute('class', 'tf-dot' + (newest ? ' newest' : '') + (p.kind === 'magnetic' ? ' mag' : ''));
      c.setAttribute('cx', p2(x)); c.setAttribute('cy', p2(y)); c.setAttribute('r', newest ? '9' : '7');
      c.setAttribute('data-angle', String(p.angle));
      c.setAttribute('data-kind', p.kind || '');
      c.setAttribute('fill-opacity', (1 - 0.7 * age).toFixed(2));
    });
  }
  function drawPointer(sv_) {
    const tf = sv_ ? sv_.toolface : null;
    if (!isNum(tf)) {
      dial.pointer.setAttribute('visibility', 'hidden');
      dial.pointer.removeAttribute('data-angle');
      dial.centre.textContent = '—';
      dial.centreKind.textContent = '';
      dial.other.setAttribute('visibility', 'hidden');
      return;
    }
    dial.pointer.setAttribute('transform', `rotate(${tf.toFixed(2)})`);
    dial.pointer.setAttribute('data-angle', String(tf));
    dial.pointer.setAttribute('data-kind', sv_.toolface_kind || '');
    dial.pointer.setAttribute('visibility', 'visible');
    dial.centre.textContent = fmtAngle(tf, 0) + '°';
    dial.centreKind.textContent = sv_.toolface_kind === 'magnetic' ? 'MTF' : 'GTF';
    const other = sv_.toolface_kind === 'magnetic' ? sv_.gtf : sv_.mtf;
    if (isNum(other)) {
      dial.other.setAttribute('transform', `rotate(${other.toFixed(2)})`);
      dial.other.setAttribute('data-angle', String(other));
      dial.other.setAttribute('visibility', 'visible');
    } else {
      dial.other.setAttribute('visibility', 'hidden');
    }
  }
  function updateTfText() {
    const c = cfg();
    const s = S.survey;
    const kindEl = $('tf-kind');
    const sw = c.tfSwitch.toFixed(1);
    if (!s) {
      kindEl.textContent = `GTF above ${sw}° inc, MTF below`;
      kindEl.dataset.kind = '';
    } else if (s.toolface_kind === 'magnetic') {
      kindEl.textContent = `MTF — magnetic below ${sw}° inc`;
      kindEl.dataset.kind = 'magnetic';
    } else {
      kindEl.textContent = `GTF — gravity above ${sw}° inc`;
      kindEl.dataset.kind = 'gravity';
    }
    $('tf-text').textContent = s && isNum(s.toolface)
      ? `toolface ${fmtAngle(s.toolface, 1)}° ${s.toolface_kind === 'magnetic' ? 'MTF' : 'GTF'}` : 'toolface —';
    let other = '';
    if (s) {
      const isMag = s.toolface_kind === 'magnetic';
      const o = isMag ? s.gtf : s.mtf;
      if (isNum(o)) other = `${isMag ? 'GTF' : 'MTF'} ${fmtAngle(o, 1)}° (hollow mark)`;
    }
    $('tf-other').textContent = other;
    let tt = '';
    if (target.enabled) {
      tt = `target ${fmtAngle(target.center, 0)}° ± ${fmt(target.half, 0)}°`;
      if (s && isNum(s.toolface)) {
        const d = wrap180(s.toolface - target.center);
        const inside = Math.abs(d) <= target.half;
        tt += ` · off by ${fmtSigned(d, 0)}° ${inside ? '(inside)' : (d > 0 ? '(right of target)' : '(left of target)')}`;
      }
    }
    $('tf-target-text').textContent = tt;
  }

  // --------------------------------------------------------------- numbers
  function setNum(id, text, undef) {
    const e = $(id);
    e.textContent = text;
    if (undef) e.setAttribute('data-undefined', 'true'); else e.removeAttribute('data-undefined');
    e.classList.toggle('undef', !!undef);
    e.classList.toggle('blank', text === '—');
  }
  function renderSurvey() {
    const s = S.survey;
    const n = north();
    $('azi-north').textContent = n.toUpperCase();
    $('azi-raw-north').textContent = n.toUpperCase();
    if (!s) return;
    setNum('inc-value', fmt(s.inc, 2), false);
    const undef = !!(s.flags && s.flags.azimuth_undefined);
    const azi = isObj(s.azi) ? s.azi[n] : null;
    const raw = isObj(s.azi_raw) ? s.azi_raw[n] : null;
    if (undef) {
      setNum('azi-value', 'undefined', true);
      setNum('azi-raw-value', 'undefined', true);
      setNum('corr-value', '—', false);
    } else {
      setNum('azi-value', fmtAngle(azi, 2), false);
      setNum('azi-raw-value', fmtAngle(raw, 2), false);
      setNum('corr-value', isNum(azi) && isNum(raw) ? fmtSigned(wrap180(azi - raw), 2) : '—', false);
    }
    $('model-value').textContent = typeof s.model === 'string' ? s.model : '—';
    const det = [];
    if (isNum(s.delta)) det.push(`polynomial δ ${fmtSigned(s.delta, 2)}°`);
    const vec = isObj(s.azi_vec) ? s.azi_vec[n] : null;
    if (isNum(vec) && isNum(raw) && !undef) det.push(`vector ${fmtAngle(vec, 2)}° (${fmtSigned(wrap180(vec - raw), 2)}°)`);
    if (s.fit_id !== null && s.fit_id !== undefined) det.push(`fit #${s.fit_id}`);
    $('corr-detail').textContent = det.join(' · ');
    const notes = [];
    if (undef) notes.push(`Azimuth undefined: near vertical (inc below ${fmt(cfg().aziMin, 1)}°)`);
    if (s.flags && s.flags.no_fit) notes.push('no fit yet: waiting for a full rotation');
    if (s.replay) notes.push('REPLAYED data — not live');
    $('survey-note').textContent = notes.join(' · ');
    drawPointer(s);
    updateTfText();
    renderQc();
    markSweepToolface();
    markFitToolface();
  }

  // -------------------------------------------------------------------- QC
  const QC = [
    { key: 'g', id: 'qc-g', name: 'G total', err: 'g_err', flag: 'qc_gravity', unit: 'g', dec: 4, limit: (c) => c.gLimit },
    { key: 'b', id: 'qc-b', name: 'B total', err: 'b_err', flag: 'qc_field', unit: 'nT', dec: 0, limit: (c) => c.bLimit },
    { key: 'dip', id: 'qc-dip', name: 'Dip', err: 'dip_err', flag: 'qc_dip', unit: '°', dec: 3, limit: (c) => c.dipLimit },
  ];
  function buildQc() {
    const box = $('qc-bars');
    box.textContent = '';
    for (const q of QC) {
      const row = el('div', { class: 'qc-row', id: q.id, 'data-zone': 'unknown', 'data-check': q.key }, box);
      el('div', { class: 'qc-name' }, row, q.name);
      const bar = sv('svg', { class: 'qc-bar', viewBox: '0 0 300 34', preserveAspectRatio: 'none' }, row);
      // zones: outside | near | within | near | outside over -1.5L .. +1.5L
      const x = (f) => 150 + f * 100;
      sv('rect', { class: 'zone outside', x: 0, y: 4, width: x(-1), height: 26 }, bar);
      sv('rect', { class: 'zone near', x: x(-1), y: 4, width: 25, height: 26 }, bar);
      sv('rect', { class: 'zone within', x: x(-0.75), y: 4, width: 150, height: 26 }, bar);
      sv('rect', { class: 'zone near', x: x(0.75), y: 4, width: 25, height: 26 }, bar);
      sv('rect', { class: 'zone outside', x: x(1), y: 4, width: 50, height: 26 }, bar);
      sv('line', { class: 'qc-zero', x1: 150, x2: 150, y1: 2, y2: 32 }, bar);
      q.marker = sv('rect', { class: 'qc-marker', x: 147, y: 0, width: 6, height: 34, visibility: 'hidden' }, bar);
      q.value = el('div', { class: 'qc-value' }, row, '—');
      q.state = el('div', { class: 'qc-state' }, row, '');
      q.row = row;
    }
  }
  function renderQc() {
    const c = cfg();
    const s = S.survey;
    const qc = s && isObj(s.qc) ? s.qc : null;
    const flags = s && isObj(s.flags) ? s.flags : {};
    const failed = [];
    for (const q of QC) {
      const L = q.limit(c);
      const e = qc ? qc[q.err] : null;
      let zone = 'unknown';
      if (isNum(e)) {
        const f = Math.abs(e) / L;
        zone = flags[q.flag] === true || f > 1 ? 'outside' : (f > 0.75 ? 'near' : 'within');
        const cl = Math.max(-1.5, Math.min(1.5, e / L));
        q.marker.setAttribute('x', (150 + cl * 100 - 3).toFixed(1));
        q.marker.setAttribute('visibility', 'visible');
        q.value.textContent = `${fmtSigned(e, q.dec)} ${q.unit}  / ±${fmt(L, q.dec)}`;
      } else {
        q.marker.setAttribute('visibility', 'hidden');
        q.value.textContent = s ? 'not checked' : '—';
      }
      if (flags[q.flag] === true) zone = 'outside';
      if (zone === 'outside') failed.push(q.name);
      q.row.setAttribute('data-zone', zone);
      q.state.textContent = { within: 'OK', near: 'NEAR', outside: 'FAIL', unknown: '' }[zone];
    }
    const p = $('qc-pass');
    if (!qc) { p.textContent = s ? 'not checked (no reference field)' : '—'; p.dataset.pass = ''; }
    else if (qc.pass === false) { p.textContent = 'FAIL: ' + (failed.length ? failed.join(', ') : 'check failed'); p.dataset.pass = 'false'; }
    else { p.textContent = 'PASS'; p.dataset.pass = 'true'; }
    const ref = [];
    if (isNum(c.refTotal)) ref.push(`B ${fmt(c.refTotal, 0)} nT`);
    if (isNum(c.refDip)) ref.push(`dip ${fmt(c.refDip, 2)}°`);
    if (ref.length) ref.push(`G ${fmt(c.gRef, 3)} g`);
    if (isNum(c.declination)) ref.push(`decl. ${fmtSigned(c.declination, 2)}°`);
    if (isNum(c.convergence)) ref.push(`grid conv. ${fmtSigned(c.convergence, 2)}°`);
    $('qc-reference').textContent = ref.length ? `Reference (${c.refFrom || 'settings'}): ${ref.join(', ')}` : 'Reference field: none configured';
  }

  // ----------------------------------------------------------------- sweep
  const sweep = { n: 0, paths: [], marker: null };
  function buildSweep(n) {
    const s = $('sweep-ring');
    s.textContent = '';
    sweep.n = n;
    sweep.paths = [];
    sv('circle', { class: 'sweep-bg', r: 104, cx: 0, cy: 0 }, s);
    for (let k = 0; k < n; k++) {
      const a0 = k * 360 / n, a1 = (k + 1) * 360 / n;
      sweep.paths.push(sv('path', { class: 'sweep-sector', d: annulusPath(62, 100, a0 + 1, a1 - 1), 'data-sector': String(k), 'data-filled': 'false' }, s));
    }
    sweep.text = sv('text', { class: 'sweep-centre', x: 0, y: 0, 'text-anchor': 'middle', 'dominant-baseline': 'central' }, s, '');
    sweep.marker = sv('circle', { class: 'sweep-tf', r: 7, cx: 0, cy: -81, visibility: 'hidden' }, s);
  }
  function renderSweep() {
    const sw = S.sweep;
    const st = S.status;
    let n = sw && Number.isInteger(sw.sectors) && sw.sectors > 0 ? sw.sectors : (st && Number.isInteger(st.sectors) && st.sectors > 0 ? st.sectors : 12);
    n = Math.min(n, 72);
    if (n !== sweep.n) buildSweep(n);
    const mask = sw && isNum(sw.mask) ? sw.mask : 0;
    let filled = 0;
    for (let k = 0; k < n; k++) {
      const on = sw ? Math.floor(mask / Math.pow(2, k)) % 2 === 1 : false;
      if (on) filled++;
      sweep.paths[k].setAttribute('data-filled', on ? 'true' : 'false');
    }
    let count = sw && isNum(sw.filled) ? sw.filled : (sw ? filled : (st && isNum(st.sectors_filled) ? st.sectors_filled : null));
    sweep.text.textContent = count === null ? '—' : `${count}/${n}`;
    $('sweep-count').textContent = count === null ? '—' : `${count} of ${n} sectors`;
    let ev = sw && isNum(sw.samples) ? `${sw.samples} samples · ` : '';
    if (sw && typeof sw.event === 'string') {
      if (sw.event === 'complete') ev += 'complete: refit';
      else if (sw.event.startsWith('restarted')) ev += sw.event;
      else ev += 'filling';
    } else if (st) ev = st.has_fit ? 'fit in force' : 'waiting for a full rotation';
    $('sweep-event').textContent = ev;
    $('sweep-ring').setAttribute('data-filled', String(count === null ? 0 : count));
    $('sweep-ring').setAttribute('data-sectors', String(n));
  }
  function markSweepToolface() {
    if (!sweep.marker) return;
    const s = S.survey;
    if (!s || !isNum(s.toolface)) { sweep.marker.setAttribute('visibility', 'hidden'); return; }
    const [x, y] = polar(81, s.toolface);
    sweep.marker.setAttribute('cx', p2(x)); sweep.marker.setAttribute('cy', p2(y));
    sweep.marker.setAttribute('visibility', 'visible');
  }

  // ------------------------------------------------------------------- fit
  const PLOT = { w: 600, h: 200, l: 78, r: 26, t: 28, b: 30 };
  const plot = {};
  function coefficientSet(fit) {
    const c = fit && isObj(fit.coefficients) ? fit.coefficients : null;
    if (!c) return null;
    let order = 0;
    for (const k in c) { const m = /^[ab](\d+)$/.exec(k); if (m) order = Math.max(order, +m[1]); }
    const a = [], b = [];
    for (let k = 0; k <= order; k++) { a.push(isNum(c['a' + k]) ? c['a' + k] : 0); b.push(isNum(c['b' + k]) ? c['b' + k] : 0); }
    return { a, b, order };
  }
  function delta(cs, phiDeg) {
    const t = phiDeg * Math.PI / 180;
    let d = cs.a[0] / 2;
    for (let k = 1; k <= cs.order; k++) d += cs.a[k] * Math.cos(k * t) + cs.b[k] * Math.sin(k * t);
    return d;
  }
  function niceMax(v) {
    if (!(v > 0)) return 0.01;
    const e = Math.pow(10, Math.floor(Math.log10(v)));
    for (const m of [1, 1.5, 2, 2.5, 3, 4, 5, 6, 8, 10]) if (m * e >= v) return m * e;
    return 10 * e;
  }
  function renderFitPlot() {
    const s = $('fit-plot');
    s.textContent = '';
    const fit = S.applied;
    const cs = coefficientSet(fit);
    const means = fit && Array.isArray(fit.sector_means) ? fit.sector_means.filter((m) => isObj(m) && isNum(m.phi) && isNum(m.delta)) : [];
    const X = (phi) => PLOT.l + (PLOT.w - PLOT.l - PLOT.r) * phi / 360;
    let ymax = 0;
    const pts = [];
    if (cs) {
      for (let p = 0; p <= 360; p += 2) { const d = delta(cs, p); pts.push([p, d]); ymax = Math.max(ymax, Math.abs(d)); }
    }
    for (const m of means) ymax = Math.max(ymax, Math.abs(m.delta));
    ymax = niceMax(ymax * 1.1);
    const Y = (d) => PLOT.t + (PLOT.h - PLOT.t - PLOT.b) * (1 - (d + ymax) / (2 * ymax));
    plot.X = X; plot.Y = Y;
    sv('rect', { class: 'plot-bg', x: PLOT.l, y: PLOT.t, width: PLOT.w - PLOT.l - PLOT.r, height: PLOT.h - PLOT.t - PLOT.b }, s);
    for (let p = 0; p <= 360; p += 90) {
      sv('line', { class: 'grid', x1: X(p), x2: X(p), y1: PLOT.t, y2: PLOT.h - PLOT.b }, s);
      sv('text', { class: 'axis', x: X(p), y: PLOT.h - PLOT.b + 22, 'text-anchor': 'middle' }, s, p + '°');
    }
    const yd = ymax >= 1 ? 1 : (ymax >= 0.1 ? 2 : 3);
    for (const d of [-ymax, 0, ymax]) {
      sv('line', { class: d === 0 ? 'grid zero' : 'grid', x1: PLOT.l, x2: PLOT.w - PLOT.r, y1: Y(d), y2: Y(d) }, s);
      sv('text', { class: 'axis', x: PLOT.l - 6, y: Y(d) + 6, 'text-anchor': 'end' }, s, (d > 0 ? '+' : d < 0 ? '−' : '') + Math.abs(d).toFixed(yd));
    }
    const survey = S.survey;
    let title;
    if (cs) title = `δ(φ) — fit #${fit.fit_id}, order ${cs.order}`;
    else if (survey && survey.fit_id !== null && survey.fit_id !== undefined) title = `fit #${survey.fit_id} in force (restored: no FIT line since mwdd started)`;
    else title = 'δ(φ) — no fit yet';
    sv('text', { class: 'plot-title', x: PLOT.l, y: 20 }, s, title);
    sv('text', { class: 'axis', x: PLOT.w - PLOT.r, y: 20, 'text-anchor': 'end' }, s, 'φ = toolface');
    if (cs) {
      const d = pts.map(([p, v], i) => (i ? 'L' : 'M') + X(p).toFixed(1) + ' ' + Y(v).toFixed(1)).join(' ');
      sv('path', { id: 'fit-curve', class: 'fit-curve', d, 'data-fit-id': String(fit.fit_id) }, s);
    }
    for (const m of means) {
      sv('circle', { class: 'fit-mean', cx: X(mod360(m.phi)).toFixed(1), cy: Y(m.delta).toFixed(1), r: 5, 'data-phi': String(m.phi), 'data-delta': String(m.delta) }, s);
    }
    plot.cursor = sv('line', { class: 'plot-cursor', x1: 0, x2: 0, y1: PLOT.t, y2: PLOT.h - PLOT.b, visibility: 'hidden' }, s);
    plot.cs = cs;
    s.setAttribute('data-fit-id', cs ? String(fit.fit_id) : '');
    markFitToolface();
    // residuals and reference as text
    const r = [];
    if (fit) {
      const rb = isObj(fit.residual_before) ? fit.residual_before : {}, ra = isObj(fit.residual_after) ? fit.residual_after : {};
      r.push(`residual before: max ${fmt(rb.max, 3)}°, rms ${fmt(rb.rms, 3)}°`);
      r.push(`after: max ${fmt(ra.max, 3)}°, rms ${fmt(ra.rms, 3)}°`);
      const ref = isObj(fit.reference) ? fit.reference : null;
      if (ref) r.push(`reference ${ref.mode || '?'} ${fmt(ref.azimuth, 2)}°` + (ref.note ? ` (${ref.note})` : ''));
      if (isObj(fit.station)) r.push(`station I ${fmt(fit.station.inc, 1)}° A ${fmt(fit.station.azi, 1)}°`);
    }
    $('fit-residuals').textContent = r.join(' · ');
  }
  function markFitToolface() {
    if (!plot.cursor) return;
    const s = S.survey;
    if (!plot.cs || !s || !isNum(s.toolface)) { plot.cursor.setAttribute('visibility', 'hidden'); return; }
    const x = plot.X(mod360(s.toolface)).toFixed(1);
    plot.cursor.setAttribute('x1', x); plot.cursor.setAttribute('x2', x);
    plot.cursor.setAttribute('visibility', 'visible');
  }
  function renderFitEvent() {
    const e = $('fit-event');
    const f = S.fit;
    if (!f) {
      e.textContent = S.status && S.status.has_fit ? 'Fit in force (restored); no refit since mwdd started' : 'No refit yet';
      e.setAttribute('data-accepted', '');
      return;
    }
    const age = S.fitAt === null ? 'before this page connected' : ageText(performance.now() - S.fitAt);
    let head, sub;
    if (f.accepted) {
      const ra = isObj(f.residual_after) ? f.residual_after : {}, rb = isObj(f.residual_before) ? f.residual_before : {};
      head = `✔ Refit #${f.fit_id} ACCEPTED`;
      sub = `residual max ${fmt(rb.max, 3)}° → ${fmt(ra.max, 3)}° · ${age}`;
      e.setAttribute('data-accepted', 'true');
    } else {
      head = `✖ Refit REFUSED: ${f.reason || 'no reason given'}`;
      sub = `the previous correction stays · ${age}`;
      e.setAttribute('data-accepted', 'false');
    }
    if (!e.firstChild || e.childNodes.length !== 2 || e.firstChild.nodeType !== 1) {
      e.textContent = '';
      el('div', { class: 'fit-event-head' }, e);
      el('div', { class: 'fit-event-sub' }, e);
    }
    if (e.firstChild.textContent !== head) e.firstChild.textContent = head;
    if (e.lastChild.textContent !== ' ' + sub) e.lastChild.textContent = ' ' + sub;
    e.setAttribute('data-fit-id', f.fit_id === undefined || f.fit_id === null ? '' : String(f.fit_id));
    e.classList.toggle('fresh', S.fitAt !== null && performance.now() - S.fitAt < 5000);
  }

  // ---------------------------------------------------------------- vector
  function renderVector() {
    const v = S.vector;
    const box = $('vector-bias');
    const stEl = $('vector-state');
    box.textContent = '';
    if (!v) {
      stEl.textContent = cfg().refTotal === null ? 'no reference field' : 'no solve yet';
      stEl.dataset.inForce = 'false';
      $('vector-detail').textContent = '';
      return;
    }
    const inf = isObj(v.in_force) ? v.in_force : null;
    const sol = isObj(v.solve) ? v.solve : null;
    stEl.textContent = inf ? `IN FORCE #${inf.id}` : 'NOT IN FORCE';
    stEl.dataset.inForce = inf ? 'true' : 'false';
    for (const ax of ['x', 'y', 'z']) {
      const cell = el('div', { class: 'bias-cell', 'data-axis': ax }, box);
      el('div', { class: 'bias-axis' }, cell, 'b' + ax);
      const val = inf ? inf['bias_' + ax] : (sol ? sol['bias_' + ax] : null);
      el('div', { class: 'bias-val' + (inf ? '' : ' muted') }, cell, fmt(val, 0));
      const sg = sol ? sol['sigma_' + ax] : null;
      el('div', { class: 'bias-sigma' }, cell, isNum(sg) ? `± ${fmt(sg, 1)} nT` : 'nT');
    }
    const d = [];
    if (typeof v.event === 'string') d.push(v.event + (v.reason ? ': ' + v.reason : ''));
    if (!inf && sol) d.push('shown: the latest solve (not used)');
    if (inf && isNum(inf.stations)) d.push(`${inf.stations} station${inf.stations === 1 ? '' : 's'}`);
    if (sol && isNum(sol.residual_rms)) d.push(`residual rms ${fmt(sol.residual_rms, 1)} nT`);
    $('vector-detail').textContent = d.join(' · ');
  }

  // ---------------------------------------------------------------- status
  function renderStatus() {
    const st = S.status;
    const ls = $('link-state');
    const ms = $('mode-state');
    if (!st) {
      ls.textContent = 'link —'; ls.dataset.state = '';
      ms.hidden = true;
      $('status-text').textContent = '';
      return;
    }
    const link = isObj(st.link) ? st.link : {};
    ls.textContent = 'link ' + (link.state || '?');
    ls.dataset.state = link.state || '';
    ms.hidden = st.mode !== 'replay';
    const parts = [];
    if (isNum(st.uptime_s)) parts.push(`mwdd up ${Math.round(st.uptime_s)} s`);
    if (isNum(link.frames)) parts.push(`frames ${link.frames}`);
    for (const [k, n] of [['timeouts', 'timeouts'], ['crc_errors', 'CRC'], ['bad_frames', 'bad frames'], ['reconnects', 'reconnects']]) {
      if (isNum(link[k]) && link[k] > 0) parts.push(`${n} ${link[k]}`);
    }
    if (isNum(st.fits)) parts.push(`fits ${st.fits}` + (st.fits_refused ? ` (${st.fits_refused} refused)` : ''));
    if (isNum(st.clients)) parts.push(`clients ${st.clients}`);
    if (isObj(st.state) && st.state.writable === false) parts.push('STATE DIRECTORY NOT WRITABLE: fits and surveys are not saved');
    if (isObj(st.record) && st.record.enabled) parts.push(st.record.recording ? 'recording' : ('recording stopped' + (st.record.error ? ': ' + st.record.error : '')));
    const cal = isObj(st.calibration) ? st.calibration : null;
    if (cal) {
      let c = cal.source === 'file' ? `calibration ${cal.id}` : 'calibration from mwdd.toml';
      if (cal.temperature_source === 'tool' && isNum(cal.temperature_c)) c += ` · tool ${fmt(cal.temperature_c, 1)} °C`;
      else if (cal.temperature_source === 'reference' && cal.source === 'file') c += ` · no tool temperature: ${fmt(cal.reference_c, 1)} °C assumed`;
      parts.push(c);
    }
    if (link.error) parts.push('link: ' + link.error);
    const t = $('status-text');
    t.textContent = parts.join(' · ');
    t.classList.toggle('warn', isObj(st.state) && st.state.writable === false);
  }

  // ---------------------------------------------------------------- alarms
  function currentAlarms() {
    const out = [];
    const w = S.web;
    if (S.open && w && w.upstream === 'connecting') {
      out.push(['mwdd-disconnected', 'mwdd NOT CONNECTED' + (w.upstream_error ? ' — ' + w.upstream_error : '')]);
    }
    const st = S.status;
    const upstreamOk = S.open && (!w || w.upstream !== 'connecting');
    if (upstreamOk && st && isObj(st.link)) {
      const l = st.link.state;
      if (l === 'down' || l === 'closed' || l === 'connecting') out.push(['link-down', 'Tool link DOWN (' + l + ')' + (st.link.error ? ' — ' + st.link.error : '')]);
      else if (l === 'tool-offline') out.push(['tool-offline', 'Tool OFFLINE' + (st.link.error ? ' — ' + st.link.error : '')]);
    }
    if (dataStale()) {
      const a = surveyAge();
      out.push(['no-data', 'NO DATA — ' + (a === null ? 'no survey received yet' : 'last survey ' + ageText(a))]);
    }
    const s = S.survey;
    if (s && s.flags && s.flags.fit_stale) out.push(['fit-stale', 'FIT STALE — the tool left the fit\'s station: correction not valid here']);
    if (s && isObj(s.qc) && s.qc.pass === false) {
      const f = s.flags || {};
      const names = [];
      if (f.qc_gravity) names.push('G total');
      if (f.qc_field) names.push('B total');
      if (f.qc_dip) names.push('dip');
      out.push(['qc-failed', 'QC FAILED — ' + (names.length ? names.join(', ') : 'a check failed')]);
    }
    // The calibration's flags: a survey taken with coefficients outside their
    // range or past their date is not one a driller should trust unsaid.
    const cal = st && isObj(st.calibration) ? st.calibration : {};
    const sf = s && s.flags ? s.flags : {};
    if (sf.calibration_temperature) {
      const range = isNum(cal.min_c) && isNum(cal.max_c) ? ` ${fmt(cal.min_c, 0)}–${fmt(cal.max_c, 0)} °C` : '';
      out.push(['calibration-temperature', `CALIBRATION RANGE — tool at ${isNum(s.temp_c) ? fmt(s.temp_c, 1) + ' °C' : '?'}, outside the calibrated${range}`]);
    }
    if (sf.calibration_expired) {
      out.push(['calibration-expired', 'CALIBRATION EXPIRED' + (cal.valid_until ? ` — valid until ${cal.valid_until}` : '') + (cal.id ? ` (${cal.id})` : '')]);
    }
    return out;
  }
  function renderAlarms() {
    const b = $('alarm-banner');
    const want = currentAlarms();
    const keys = new Set(want.map((a) => a[0]));
    for (const c of Array.from(b.children)) if (!keys.has(c.getAttribute('data-alarm'))) c.remove();
    for (const [k, text] of want) {
      let c = b.querySelector(`[data-alarm="${k}"]`);
      if (!c) c = el('div', { class: 'alarm', 'data-alarm': k }, b);
      if (c.textContent !== text) c.textContent = text;
    }
    // keep the configured order
    for (const [k] of want) b.appendChild(b.querySelector(`[data-alarm="${k}"]`));
    b.hidden = want.length === 0;
  }

  // ------------------------------------------------------------ stale/ages
  function renderAges() {
    const a = surveyAge();
    const stale = dataStale();
    const txt = a === null ? 'no data' : ageText(a);
    for (const id of ['inc', 'azi', 'azi-raw']) {
      $(id + '-age').textContent = txt;
      const box = $(id + '-box');
      box.classList.toggle('stale', stale);
      box.setAttribute('data-stale', String(stale));
    }
    $('corr-box').classList.toggle('stale', stale);
    $('tf-age').textContent = txt + (stale ? ' — STALE' : '');
    $('tf-dial').classList.toggle('stale', stale);
    $('tf-dial').setAttribute('data-stale', String(stale));
    document.body.classList.toggle('data-stale', stale);
  }

  // ---------------------------------------------------------------- table
  const TABLE_COLS = (u, n, course) => [
    ['id', '#'], ['time', 'Time UTC'], ['md', `MD ${u}`], ['inc', 'Inc °'], ['raw', 'Az raw (mag) °'], ['vec', 'Az vec (mag) °'],
    ['azi', `Az corr (${n}) °`], ['g', 'G g'], ['b', 'B nT'], ['dip', 'Dip °'], ['qc', 'QC'],
    ['tvd', `TVD ${u}`], ['north', `N ${u}`], ['east', `E ${u}`], ['vs', `VS ${u}`], ['dls', `DLS °/${course}`],
  ];
  function renderTable() {
    const t = S.table;
    const u = t && t.units === 'ft' ? 'ft' : (t ? 'm' : webUnits());
    const n = t && (t.north === 'grid' || t.north === 'true') ? t.north : north();
    const course = t && typeof t.dls_course === 'string' ? t.dls_course.replace(/^(\d+)(m|ft)$/, '$1 $2') : (u === 'ft' ? '100 ft' : '30 m');
    const head = $('survey-head');
    head.textContent = '';
    const tips = {
      raw: 'raw azimuth, magnetic north (as in surveys.csv)',
      vec: 'azimuth with the vector model\'s biases removed, magnetic north (as in surveys.csv)',
      azi: `the compensated azimuth in ${n} north (declination${n === 'grid' ? ' and grid convergence' : ''} applied)`,
    };
    for (const [k, label] of TABLE_COLS(u, n, course)) {
      const th = el('th', { 'data-col': k, scope: 'col' }, head, label);
      if (tips[k]) th.title = tips[k];
    }
    const body = $('survey-rows');
    body.textContent = '';
    const rows = t && Array.isArray(t.rows) ? t.rows.slice() : [];
    rows.reverse(); // newest first
    for (const row of rows) {
      if (!isObj(row) || !isObj(row.survey)) continue;
      const s = row.survey;
      const wp = isObj(row.wellpath) ? row.wellpath : null;
      const tr = el('tr', { 'data-id': String(s.id) }, body);
      let md = wp && isNum(wp.md) ? wp.md : (isNum(s.md_m) ? (u === 'ft' ? s.md_m / 0.3048 : s.md_m) : null);
      const undef = s.azimuth_defined === false;
      const azT = n === 'grid' ? s.azimuth_grid_deg : s.azimuth_true_deg;
      const qc = isObj(s.qc) ? s.qc : null;
      let qcText = '—', qcFail = false;
      if (qc) {
        const failed = [];
        for (const [k, nm] of [['gravity', 'G'], ['field', 'B'], ['dip', 'dip']]) {
          if (isObj(qc[k]) && qc[k].checked && qc[k].pass === false) failed.push(nm);
        }
        const checked = ['gravity', 'field', 'dip'].some((k) => isObj(qc[k]) && qc[k].checked);
        if (qc.pass === false || failed.length) { qcText = 'FAIL ' + failed.join(' '); qcFail = true; }
        else if (checked) qcText = 'PASS';
        else qcText = 'not checked';
      }
      const utc = typeof s.utc === 'string' ? s.utc.replace('T', ' ').replace(/\.\d+Z$|Z$/, '') : '—';
      const cells = {
        id: String(s.id), time: utc, md: fmt(md, 2), inc: fmt(s.inclination_deg, 2),
        raw: undef ? 'undef' : fmtAngle(s.azimuth_raw_deg, 2), vec: undef ? 'undef' : fmtAngle(s.azimuth_vector_deg, 2),
        azi: undef ? 'undef' : fmtAngle(azT, 2), g: fmt(s.total_gravity_g, 4), b: fmt(s.total_field_nt, 0), dip: fmt(s.dip_deg, 2),
        qc: qcText, tvd: fmt(wp && wp.tvd, 2), north: fmt(wp && wp.north, 2), east: fmt(wp && wp.east, 2), vs: fmt(wp && wp.vs, 2), dls: fmt(wp && wp.dls, 2),
      };
      for (const [k] of TABLE_COLS(u, n, course)) {
        const td = el('td', { 'data-col': k }, tr, cells[k]);
        if (k === 'qc') td.classList.add(qcFail ? 'fail' : (qcText === 'PASS' ? 'pass' : 'muted'));
        if (k === 'azi') td.classList.add('strong');
      }
      if (qcFail) tr.classList.add('fail');
      if (s.trigger === 'command') tr.classList.add('by-command');
    }
    if (!rows.length) {
      const tr = el('tr', { class: 'empty' }, body);
      el('td', { colspan: '16' }, tr, t ? 'No station surveys logged yet' : 'Waiting for the survey table');
    }
    const total = t && isNum(t.total) ? t.total : rows.length;
    $('survey-count').textContent = t ? (total > rows.length ? `(last ${rows.length} of ${total})` : `(${total})`) : '';
    $('survey-md-unit').textContent = webUnits();
    $('survey-table').setAttribute('data-units', u);
  }

  // -------------------------------------------------------------- commands
  function commandsOn() { return !!(S.web && S.web.commands === true); }
  function setResult(text, state) {
    const r = $('command-result');
    r.textContent = text;
    r.setAttribute('data-state', state || '');
  }
  function renderCommands() {
    const on = commandsOn() && S.open;
    for (const id of ['survey-md', 'survey-force', 'take-survey']) $(id).disabled = !on;
    $('survey-form').classList.toggle('disabled', !on);
    const r = $('command-result');
    if (S.web && !commandsOn()) {
      setResult('commands are off in mwd-web\'s configuration', 'off');
      $('take-survey').title = 'commands are off in mwd-web\'s configuration';
    } else {
      $('take-survey').title = '';
      if (r.getAttribute('data-state') === 'off') setResult('', '');
    }
    renderToken();
  }
  function renderToken() {
    const has = store.get('mwd.token', '') !== '';
    const typed = $('token-input').value !== '';
    $('token-state').textContent = has ? 'token saved' : 'no token';
    $('token-save').textContent = typed || !has ? 'Save' : 'Forget';
    $('token-input').placeholder = has ? '•••••• (saved)' : 'enter token';
  }
  function saveToken() {
    const i = $('token-input');
    if (i.value !== '') { store.set('mwd.token', i.value); i.value = ''; }
    else store.del('mwd.token');
    renderToken();
  }
  function send(obj) {
    if (!S.ws || S.ws.readyState !== WebSocket.OPEN) return false;
    S.ws.send(JSON.stringify(obj));
    return true;
  }
  function takeSurvey(ev) {
    ev.preventDefault();
    if (!commandsOn()) { setResult('commands are off in mwd-web\'s configuration', 'off'); return; }
    const cmd = { cmd: 'survey', id: S.nextId++ };
    const mdText = $('survey-md').value.trim();
    let mdLabel = '';
    if (mdText !== '') {
      const v = parseFloat(mdText);
      if (!isNum(v) || v < 0) { setResult('MD must be a number of ' + webUnits() + ' (or empty)', 'error'); return; }
      cmd.md_m = webUnits() === 'ft' ? v * 0.3048 : v;
      mdLabel = ` at MD ${v} ${webUnits()}`;
    }
    if ($('survey-force').checked) cmd.force = true;
    const tok = store.get('mwd.token', '');
    if (tok !== '') cmd.token = tok;
    if (!send(cmd)) { setResult('not connected to mwd-web: the survey was not requested', 'error'); return; }
    S.pending.set(cmd.id, { kind: 'survey', at: performance.now(), text: `survey${mdLabel}`,
      md: isNum(cmd.md_m) ? cmd.md_m : null });
    setResult(`Survey${mdLabel} requested (#${cmd.id})…`, 'pending');
  }
  function onCommandResult(m) {
    const p = S.pending.get(m.id);
    if (p) S.pending.delete(m.id);
    const what = p ? p.text : `command #${m.id}`;
    const reply = isObj(m.reply) ? m.reply : null;
    if (m.ok === true) {
      let t = `✔ ${what}: accepted`;
      if (reply && reply.note) t += ` — ${reply.note}`;
      if (p && p.kind === 'survey') t += '; waiting for the station survey…';
      setResult(t, 'ok');
      if (p && p.kind === 'survey') {
        // mwdd's SURVEY_REQUEST reply and its STATION line can come in either
        // order: a command-triggered STATION with this command's depth that
        // came after the command was sent is this command's survey.
        const md = reply && (isNum(reply.md_m) || reply.md_m === null) ? reply.md_m : p.md;
        const want = { md, at: p.at, text: p.text };
        const early = S.earlyStation;
        S.earlyStation = null;
        if (early && stationMatches(want, early.m, early.at)) reportStation(early.m);
        else S.awaitStation = want;
      }
    } else {
      const msg = reply && typeof reply.message === 'string' && reply.message ? reply.message : '';
      const err = typeof m.error === 'string' ? m.error : '';
      let t;
      if (msg) t = `✖ ${what}: ${msg}` + (err && !msg.includes(err) ? ` (${err})` : '');
      else t = `✖ ${what} refused: ${err || 'no reason given'}`;
      if (reply && typeof reply.detail === 'string' && reply.detail) t += ' — ' + reply.detail;
      setResult(t, 'refused');
      if (p && p.kind === 'survey') S.earlyStation = null;
    }
  }
  const STATION_WAIT_MS = 30000;
  function sameMd(a, b) {
    const na = isNum(a) ? a : null, nb = isNum(b) ? b : null;
    if (na === null || nb === null) return na === nb;
    return Math.abs(na - nb) <= 0.0005 + 1e-9 * Math.abs(na);
  }
  // Is STATION m (received at performance.now() `at`) the survey of the
  // command `want` ({md, at})? Only a command-triggered survey with
  // the command's depth, received after the command was sent and not long
  // after: a still-triggered survey is never the command's.
  function stationMatches(want, m, at) {
    const s = isObj(m.survey) ? m.survey : {};
    return s.trigger === 'command' && at >= want.at &&
      at - want.at <= STATION_WAIT_MS && sameMd(want.md, s.md_m);
  }
  function reportStation(m) {
    const sv_ = isObj(m.survey) ? m.survey : {};
    if (m.logged === false) { setResult(`✖ station survey NOT logged: ${m.error || 'unknown error'}`, 'error'); return; }
    const md = isNum(sv_.md_m) ? ` at MD ${fmt(webUnits() === 'ft' ? sv_.md_m / 0.3048 : sv_.md_m, 2)} ${webUnits()}` : ' (no depth)';
    setResult(`✔ survey #${sv_.id} logged${md}: inc ${fmt(sv_.inclination_deg, 2)}°, azi ${fmtAngle(north() === 'grid' ? sv_.azimuth_grid_deg : sv_.azimuth_true_deg, 2)}°`, 'ok');
  }
  function expirePending() {
    const now = performance.now();
    for (const [id, p] of S.pending) {
      if (now - p.at > 15000) { S.pending.delete(id); setResult(`✖ ${p.text}: no answer from mwd-web`, 'error'); }
    }
    if (S.awaitStation && now - S.awaitStation.at > STATION_WAIT_MS) {
      const w = S.awaitStation;
      S.awaitStation = null;
      setResult(`✖ ${w.text}: accepted, but no station survey was reported`, 'error');
    }
    if (S.earlyStation && now - S.earlyStation.at > STATION_WAIT_MS) S.earlyStation = null;
  }

  // -------------------------------------------------------------- messages
  function resetForConnection() {
    S.web = null; S.status = null; S.fit = null; S.fitAt = null; S.applied = null; S.vector = null;
    S.sweep = null; S.table = null; S.pending.clear();
    S.awaitStation = null; S.earlyStation = null;
  }
  const handlers = {
    WEB(m) {
      const first = !S.web;
      const prevUp = S.web ? S.web.upstream : null;
      S.web = m;
      if (first) S.backoff = 500;
      if (prevUp === 'connected' && m.upstream === 'connecting') {
        // mwdd went away: its state is unknown until the next STATE
        S.status = null; S.sweep = null;
      }
      $('release').textContent = typeof m.release === 'string' ? 'mwd-web ' + m.release : '';
      drawHistory();
      renderSurvey(); renderCommands(); renderStatus(); renderTable(); renderSweep(); renderVector(); renderFitPlot(); renderFitEvent();
    },
    STATE(m) {
      if (isObj(m.settings)) S.settings = m.settings;
      S.fit = isObj(m.fit) ? m.fit : null;
      S.fitAt = null;
      S.applied = S.fit && S.fit.accepted ? S.fit : null;
      S.vector = isObj(m.vector) ? m.vector : null;
      S.sweep = null;
      if (isObj(m.status)) S.status = m.status;
      renderStatus(); renderSweep(); renderFitEvent(); renderFitPlot(); renderVector(); renderQc(); updateTfText();
    },
    SURVEY_TABLE(m) { S.table = m; renderTable(); },
    SURVEY(m) {
      if (m.valid === false) {
        S.rejected = typeof m.reason === 'string' ? m.reason : 'rejected';
        S.rejectedAt = performance.now();
        return;
      }
      S.survey = m;
      S.surveyAt = performance.now();
      S.rejected = null;
      if (isNum(m.toolface)) {
        S.history.push({ angle: m.toolface, kind: m.toolface_kind });
        if (S.history.length > 60) S.history.splice(0, S.history.length - 60);
        drawHistory();
      }
      renderSurvey();
      renderAges();
    },
    SWEEP(m) { S.sweep = m; renderSweep(); },
    FIT(m) {
      S.fit = m; S.fitAt = performance.now();
      if (m.accepted) { S.applied = m; renderFitPlot(); }
      renderFitEvent();
    },
    VECTOR(m) { S.vector = m; renderVector(); renderQc(); },
    STATION(m) {
      const sv_ = isObj(m.survey) ? m.survey : {};
      const now = performance.now();
      if (m.logged === false) setResult(`✖ station survey NOT logged: ${m.error || 'unknown error'}`, 'error');
      if (S.awaitStation && stationMatches(S.awaitStation, m, now)) {
        S.awaitStation = null;
        reportStation(m);
      } else if (sv_.trigger === 'command') {
        // Before this page's COMMAND_RESULT, perhaps: kept while one of its
        // survey commands is unanswered, and matched when the result comes.
        let waiting = false;
        for (const [, p] of S.pending) if (p.kind === 'survey' && now >= p.at) waiting = true;
        if (waiting) S.earlyStation = { m, at: now };
      }
    },
    STATUS(m) { S.status = m; renderStatus(); if (!S.sweep) renderSweep(); if (!S.fit) renderFitEvent(); },
    COMMAND_RESULT(m) { onCommandResult(m); },
    ERROR(m) { diag('mwd-web', typeof m.message === 'string' ? m.message : 'error'); },
  };
  function onMessage(ev) {
    if (typeof ev.data !== 'string') return;
    let m;
    try { m = JSON.parse(ev.data); } catch (e) { diag('bad JSON from mwd-web', e); return; }
    if (!isObj(m) || typeof m.class !== 'string') return;
    const h = Object.prototype.hasOwnProperty.call(handlers, m.class) ? handlers[m.class] : null;
    if (!h) return; // unknown classes are ignored
    try { h(m); } catch (e) { diag(m.class, e); }
    try { renderAlarms(); } catch (e) { diag('alarms', e); }
  }

  // ------------------------------------------------------------- websocket
  function wsUrl() { return (location.protocol === 'https:' ? 'wss://' : 'ws://') + location.host + '/ws'; }
  function setConn(state, text) {
    const c = $('conn-state');
    c.setAttribute('data-state', state);
    c.textContent = text;
  }
  function connect() {
    S.retryAt = null;
    let ws;
    try { ws = new WebSocket(wsUrl()); } catch (e) { diag('websocket', e); scheduleReconnect(); return; }
    S.ws = ws;
    setConn('reconnecting', S.everConnected ? 'Reconnecting…' : 'Connecting…');
    ws.onopen = guard('open', () => {
      if (S.ws !== ws) return;
      S.open = true; S.everConnected = true;
      resetForConnection();
      setConn('connected', 'Connected');
      renderCommands();
    });
    ws.onmessage = (ev) => { if (S.ws === ws) onMessage(ev); };
    ws.onerror = () => { /* onclose follows */ };
    ws.onclose = guard('close', () => {
      if (S.ws !== ws) return;
      S.ws = null;
      S.open = false;
      for (const [, p] of S.pending) setResult(`✖ ${p.text}: the connection to mwd-web was lost`, 'error');
      S.pending.clear();
      scheduleReconnect();
      renderCommands(); renderAlarms();
    });
  }
  function scheduleReconnect() {
    const d = S.backoff;
    S.backoff = Math.min(5000, S.backoff * 2);
    S.retryAt = performance.now() + d;
    setConn('reconnecting', `Reconnecting in ${(d / 1000).toFixed(1)} s…`);
    setTimeout(connect, d);
  }

  // ------------------------------------------------------------------ tick
  function tick() {
    const now = new Date();
    $('clock').textContent = now.toISOString().slice(11, 19) + ' UTC';
    renderAges();
    renderAlarms();
    renderFitEvent();
    expirePending();
    if (S.retryAt !== null) {
      const left = Math.max(0, S.retryAt - performance.now());
      setConn('reconnecting', `Reconnecting in ${(left / 1000).toFixed(1)} s…`);
    }
  }

  // ------------------------------------------------------------------ init
  function init() {
    initTheme();
    initTarget();
    buildDial();
    buildQc();
    renderSweep();
    renderFitPlot();
    renderVector();
    renderTable();
    renderSurvey();
    renderQc();
    updateTfText();
    renderCommands();
    $('survey-form').addEventListener('submit', guard('take survey', takeSurvey));
    $('token-save').addEventListener('click', guard('token', saveToken));
    $('token-input').addEventListener('input', guard('token', renderToken));
    $('token-input').addEventListener('keydown', guard('token', (e) => {
      if (e.key === 'Enter') { e.preventDefault(); saveToken(); }
    }));
    $('diag-clear').addEventListener('click', (e) => {
      e.stopPropagation();
      diagItems.length = 0; $('diag-list').textContent = ''; $('diagnostics').hidden = true;
    });
    $('diag-summary').addEventListener('click', () => {
      const d = $('diagnostics');
      d.classList.toggle('open');
      $('diag-summary').setAttribute('aria-expanded', String(d.classList.contains('open')));
    });
    setInterval(guard('tick', tick), 100);
    tick();
    connect();
  }
  window.addEventListener('error', (e) => { diag('page', e.error || e.message); });
  if (document.readyState === 'loading') document.addEventListener('DOMContentLoaded', guard('init', init));
  else guard('init', init)();
}());
