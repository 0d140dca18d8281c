// The plan viewer: a loaded scene drawn per floor from GetSceneMap, a mission compiled or translated, and a plan
// from a clicked start streamed from POST /v1/Plan (Server-Sent Events read with fetch, since EventSource cannot
// POST) with each improving path, the cost and its lower bound over time, the rooms entered and the remaining
// mission per automaton state. Plain DOM and SVG; every call goes to this server only and carries the token the
// user typed. Map coordinates are the scene's metres with y negated (SVG's y points down).
'use strict';

(() => {
  const SVG_NS = 'http://www.w3.org/2000/svg';
  const TOKEN_KEY = 'sgplan.viewer.token';
  const CONFIGS = ['ALL', 'NO_LLM', 'ASTAR', 'OCC', 'OBJ', 'ROOM', 'FLR'];
  const LABEL_FONT_PX = 12;
  const LABEL_PAD_PX = 2;
  const OLD_PATHS_KEPT = 4;
  const MAX_OBJECT_ELEMENTS = 1500;  // beyond it objects are one path, without a tooltip each

  const $ = (id) => document.getElementById(id);

  const state = {
    sceneId: '',
    map: null,              // SceneMap JSON
    views: new Map(),       // floorId -> FloorView
    activeFloor: '',
    names: new Map(),       // "room_12" / "object_3" / "floor_1" -> name
    mission: null,          // Mission JSON
    initialState: 0,        // the automaton's start, from its HOA
    plan: null,             // the running or last plan: {controller, updates, start}
    path: [],               // waypoints of the best path so far
    waypoint: 0,
  };

  // ---- small helpers ------------------------------------------------------------------------------------------

  function svgEl(tag, attrs, parent) {
    const el = document.createElementNS(SVG_NS, tag);
    for (const [k, v] of Object.entries(attrs || {})) el.setAttribute(k, String(v));
    if (parent) parent.appendChild(el);
    return el;
  }

  function htmlEl(tag, text, className) {
    const el = document.createElement(tag);
    if (text !== undefined) el.textContent = text;
    if (className) el.className = className;
    return el;
  }

  const num = (v) => (v === undefined || v === null ? 0 : Number(v));
  const fmtInt = (v) => num(v).toLocaleString('en-US');

  function fmtNumber(v, digits = 3) {
    if (!Number.isFinite(v)) return String(v);
    const a = Math.abs(v);
    if (a !== 0 && (a < 1e-3 || a >= 1e6)) return v.toExponential(2);
    return Number(v.toPrecision(digits + 1)).toString();
  }

  function showMessage(text, kind = 'error') {
    const el = $('message');
    el.textContent = text;
    el.className = 'message ' + kind;
  }

  // "room_12" in a server text, followed by the room's name when the map has it.
  function withNames(text) {
    return String(text).replace(/\b(room|object|floor)_(\d+)\b/g, (id) => {
      const name = state.names.get(id);
      return name ? `${id} (${name})` : id;
    });
  }

  const floorName = (floorId) => state.names.get(`floor_${floorId}`) || `floor_${floorId}`;

  // ---- the API --------------------------------------------------------------------------------------------------

  class ApiError extends Error {
    constructor(httpStatus, body) {
      const status = body && body.status ? body.status : `HTTP ${httpStatus}`;
      super(`${status}: ${(body && body.message) || 'no message'}`);
      this.status = status;
      this.httpStatus = httpStatus;
      this.serverMessage = (body && body.message) || '';
    }
  }

  function requestHeaders() {
    const headers = { 'Content-Type': 'application/json' };
    const token = $('token').value.trim();
    if (token) headers.Authorization = `Bearer ${token}`;
    return headers;
  }

  async function errorOf(response) {
    const text = await response.text();
    try {
      return new ApiError(response.status, JSON.parse(text));
    } catch (_) {
      return new ApiError(response.status, { message: text.slice(0, 300) });
    }
  }

  async function call(method, body) {
    const response = await fetch(`/v1/${method}`, {
      method: 'POST', headers: requestHeaders(), body: JSON.stringify(body || {}),
    });
    if (!response.ok) throw await errorOf(response);
    return response.json();
  }

  // Calls `onEvent(name, data)` for each event of a text/event-stream body until it ends.
  async function readServerSentEvents(body, onEvent) {
    const reader = body.pipeThrough(new TextDecoderStream()).getReader();
    let buffer = '';
    for (;;) {
      const { value, done } = await reader.read();
      if (done) break;
      buffer += value.replace(/\r\n?/g, '\n');
      let end;
      while ((end = buffer.indexOf('\n\n')) >= 0) {
        const block = buffer.slice(0, end);
        buffer = buffer.slice(end + 2);
        const event = parseEventBlock(block);
        if (event) onEvent(event.name, event.data);
      }
    }
  }

  function parseEventBlock(block) {
    let name = 'message';
    const data = [];
    for (const line of block.split('\n')) {
      if (line === '' || line.startsWith(':')) continue;  // comments are the server's heartbeats
      const colon = line.indexOf(':');
      const field = colon < 0 ? line : line.slice(0, colon);
      const value = colon < 0 ? '' : line.slice(colon + 1).replace(/^ /, '');
      if (field === 'event') name = value;
      if (field === 'data') data.push(value);
    }
    return data.length ? { name, data: data.join('\n') } : null;
  }

  // ---- scenes ---------------------------------------------------------------------------------------------------

  async function refreshScenes(choose) {
    const select = $('scene-select');
    const list = await call('ListScenes', {});
    const scenes = list.scenes || [];
    select.replaceChildren(new Option(scenes.length ? 'choose a scene' : 'no scene loaded', ''));
    for (const s of scenes) {
      select.appendChild(new Option(`${s.sceneId} — ${fmtInt(s.numNodes)} nodes, ${s.numFloors} floor(s)`,
        s.sceneId));
    }
    const wanted = choose || state.sceneId || (scenes.length === 1 ? scenes[0].sceneId : '');
    if (wanted && scenes.some((s) => s.sceneId === wanted)) {
      select.value = wanted;
      if (wanted !== state.sceneId || !state.map) await chooseScene(wanted);
    }
  }

  async function loadScenePath(event) {
    event.preventDefault();
    const path = $('load-path').value.trim();
    if (!path) return showMessage('Give a path under one of the server\'s --data-root directories.');
    const request = { path };
    const id = $('load-id').value.trim();
    if (id) request.sceneId = id;
    $('load-submit').disabled = true;
    showMessage(`Loading ${path}…`, 'note');
    try {
      const info = await call('LoadScene', request);
      showMessage(`Loaded ${info.sceneId}: ${fmtInt(info.numNodes)} nodes in ${fmtNumber(num(info.loadSeconds))} s.`,
        'note');
      await refreshScenes(info.sceneId);
    } catch (err) {
      showMessage(`LoadScene failed — ${err.message}`);
    } finally {
      $('load-submit').disabled = false;
    }
  }

  async function chooseScene(sceneId) {
    stopPlan();
    clearPlan();
    setMission(null);
    state.sceneId = sceneId;
    state.map = null;
    drawFloors(null);
    if (!sceneId) return;
    $('scene-info').textContent = 'Loading the map…';
    const started = performance.now();
    try {
      const map = await call('GetSceneMap', { sceneId });
      if (state.sceneId !== sceneId) return;
      state.map = map;
      indexNames(map);
      drawFloors(map);
      const rooms = map.floors.reduce((n, f) => n + f.rooms.length, 0);
      const nodes = map.floors.reduce((n, f) => n + num(f.numNodes), 0);
      $('scene-info').textContent = `${map.floors.length} floor(s), ${rooms} rooms, ${fmtInt(nodes)} nodes; ` +
        `version ${map.version}; map in ${Math.round(performance.now() - started)} ms.`;
      showMessage('', 'note');
    } catch (err) {
      $('scene-info').textContent = '';
      showMessage(`GetSceneMap failed — ${err.message}`);
    }
  }

  function indexNames(map) {
    state.names.clear();
    for (const floor of map.floors) {
      state.names.set(`floor_${floor.floorId}`, floor.name);
      for (const room of floor.rooms) state.names.set(`room_${room.roomId}`, room.name);
      for (const object of floor.objects) state.names.set(`object_${object.objectId}`, object.name);
    }
  }

  // ---- floors and the map ----------------------------------------------------------------------------------------

  function drawFloors(map) {
    $('maps').replaceChildren();
    $('floor-tabs').replaceChildren();
    state.views.clear();
    state.activeFloor = '';
    $('maps').dataset.sceneId = map ? map.sceneId : '';
    if (!map) return;
    for (const floor of map.floors) {
      const view = createFloorView(floor);
      state.views.set(floor.floorId, view);
      $('maps').appendChild(view.svg);
      $('floor-tabs').appendChild(view.tab);
    }
    if (map.floors.length) showFloor(map.floors[0].floorId);
  }

  function createFloorView(floor) {
    const svg = svgEl('svg', {
      class: 'map', role: 'img', 'aria-label': `map of ${floor.name}`, 'data-floor-id': floor.floorId,
    });
    svg.setAttribute('hidden', '');
    const layers = {};
    for (const name of ['free', 'rooms', 'objects', 'labels', 'paths', 'markers']) {
      layers[name] = svgEl('g', { class: `layer-${name}` }, svg);
    }
    const tab = htmlEl('button', `${floor.name} (${fmtInt(floor.numNodes)} nodes)`);
    tab.type = 'button';
    tab.setAttribute('role', 'tab');
    tab.dataset.floorId = floor.floorId;
    tab.addEventListener('click', () => showFloor(floor.floorId));
    const view = { floor, svg, layers, tab, box: null, relayout: 0 };
    drawFreeSpace(floor.freeSpace, layers.free);
    drawRooms(floor, layers.rooms);
    drawObjects(view);
    fitView(view);
    attachPanZoom(view);
    return view;
  }

  function showFloor(floorId) {
    state.activeFloor = floorId;
    for (const [id, view] of state.views) {
      const active = id === floorId;
      view.svg.toggleAttribute('hidden', !active);
      view.tab.setAttribute('aria-selected', String(active));
    }
    const view = state.views.get(floorId);
    if (view) relayout(view);  // sizes in pixels can only be measured on the shown floor
  }

  function drawFreeSpace(raster, layer) {
    const width = num(raster && raster.width);
    const height = num(raster && raster.height);
    if (!width || !height) return;
    const cells = atob(raster.cells || '');
    const canvas = document.createElement('canvas');
    canvas.width = width;
    canvas.height = height;
    const context = canvas.getContext('2d');
    const image = context.createImageData(width, height);
    for (let row = 0; row < height; row++) {
      const from = row * width;
      const to = (height - 1 - row) * width;  // raster rows go up in y, image rows down
      for (let col = 0; col < width; col++) {
        if (cells.charCodeAt(from + col) === 0) continue;
        const p = (to + col) * 4;
        image.data[p] = 252; image.data[p + 1] = 251; image.data[p + 2] = 248; image.data[p + 3] = 255;
      }
    }
    context.putImageData(image, 0, 0);
    const size = num(raster.cellSize);
    svgEl('image', {
      href: canvas.toDataURL('image/png'), class: 'free-space', preserveAspectRatio: 'none',
      x: num(raster.originX), y: -(num(raster.originY) + height * size), width: width * size, height: height * size,
    }, layer);
  }

  const roomHue = (i) => (i * 137.508) % 360;

  function drawRooms(floor, layer) {
    floor.rooms.forEach((room, i) => {
      const points = room.outline.map((p) => `${num(p.x)},${-num(p.y)}`).join(' ');
      const el = svgEl(room.outline.length >= 3 ? 'polygon' : 'polyline', {
        points, class: 'room', 'data-room-id': room.roomId, 'vector-effect': 'non-scaling-stroke',
        fill: `hsl(${roomHue(i)}, 60%, 62%)`, stroke: `hsl(${roomHue(i)}, 45%, 38%)`,
      }, layer);
      svgEl('title', {}, el).textContent =
        `${room.name} — room_${room.roomId}, ${fmtInt(room.numNodes)} nodes`;
    });
  }

  function drawObjects(view) {
    const { floor, layers } = view;
    if (floor.objects.length <= MAX_OBJECT_ELEMENTS) {
      for (const object of floor.objects) {
        const dot = svgEl('circle', {
          class: 'object px-sized', 'data-px': 3, cx: num(object.position && object.position.x),
          cy: -num(object.position && object.position.y), r: 0,
        }, layers.objects);
        svgEl('title', {}, dot).textContent = `${object.name} — object_${object.objectId}`;
      }
    } else {
      view.objectPath = svgEl('path', { class: 'object' }, layers.objects);
    }
  }

  // Many objects: one path of small squares, rebuilt for each zoom so they stay a few pixels wide.
  function resizeObjectPath(view, scale) {
    if (!view.objectPath) return;
    const h = 2 / scale;
    const d = view.floor.objects.map((o) => {
      const x = num(o.position && o.position.x) - h;
      const y = -num(o.position && o.position.y) - h;
      return `M${x} ${y}h${2 * h}v${2 * h}h${-2 * h}z`;
    });
    view.objectPath.setAttribute('d', d.join(''));
  }

  // ---- pan and zoom ---------------------------------------------------------------------------------------------

  function fitView(view) {
    const b = view.floor.bounds || {};
    const w = Math.max(num(b.maxX) - num(b.minX), 1);
    const h = Math.max(num(b.maxY) - num(b.minY), 1);
    const margin = 0.04 * Math.max(w, h);
    view.box = { x: num(b.minX) - margin, y: -num(b.maxY) - margin, w: w + 2 * margin, h: h + 2 * margin };
    view.fullWidth = view.box.w;
    applyViewBox(view);
  }

  function applyViewBox(view) {
    const { x, y, w, h } = view.box;
    view.svg.setAttribute('viewBox', `${x} ${y} ${w} ${h}`);
    clearTimeout(view.relayout);
    view.relayout = setTimeout(() => relayout(view), 80);
  }

  // Screen pixels per metre of the shown floor (0 while hidden).
  function pixelsPerMetre(view) {
    const m = view.svg.getScreenCTM();
    return m ? Math.hypot(m.a, m.b) : 0;
  }

  function clientToMap(view, clientX, clientY) {
    const point = view.svg.createSVGPoint();
    point.x = clientX;
    point.y = clientY;
    const m = view.svg.getScreenCTM();
    const p = m ? point.matrixTransform(m.inverse()) : point;
    return { x: p.x, y: -p.y };
  }

  function zoomAbout(view, at, factor) {
    const w = Math.min(Math.max(view.box.w * factor, view.fullWidth / 400), view.fullWidth * 4);
    const k = w / view.box.w;
    const ay = -at.y;
    view.box = { x: at.x - (at.x - view.box.x) * k, y: ay - (ay - view.box.y) * k, w, h: view.box.h * k };
    applyViewBox(view);
  }

  function attachPanZoom(view) {
    const svg = view.svg;
    let drag = null;
    svg.addEventListener('wheel', (e) => {
      e.preventDefault();
      zoomAbout(view, clientToMap(view, e.clientX, e.clientY), Math.exp(e.deltaY * 0.0015));
    }, { passive: false });
    svg.addEventListener('pointerdown', (e) => {
      if (e.button !== 0) return;
      drag = { x: e.clientX, y: e.clientY, box: { ...view.box }, moved: false };
      svg.setPointerCapture(e.pointerId);
    });
    svg.addEventListener('pointermove', (e) => {
      if (!drag) return;
      const dx = e.clientX - drag.x;
      const dy = e.clientY - drag.y;
      if (!drag.moved && Math.hypot(dx, dy) < 4) return;
      drag.moved = true;
      const scale = pixelsPerMetre(view) || 1;
      view.box = { ...drag.box, x: drag.box.x - dx / scale, y: drag.box.y - dy / scale };
      applyViewBox(view);
    });
    svg.addEventListener('pointerup', (e) => {
      const click = drag && !drag.moved;
      drag = null;
      if (click) planFromClick(view, e.clientX, e.clientY);
    });
    svg.addEventListener('pointercancel', () => { drag = null; });
  }

  // ---- sizes in pixels: labels, markers, objects -----------------------------------------------------------------

  function relayout(view) {
    const scale = pixelsPerMetre(view);
    if (!scale) return;
    for (const el of view.svg.querySelectorAll('.px-sized')) el.setAttribute('r', num(el.dataset.px) / scale);
    resizeObjectPath(view, scale);
    layoutLabels(view, scale);
  }

  function boxInsidePolygon(box, polygon) {
    const corners = [[box.x, box.y], [box.x + box.w, box.y], [box.x, box.y + box.h], [box.x + box.w, box.y + box.h]];
    return corners.every(([x, y]) => pointInPolygon(x, y, polygon));
  }

  function pointInPolygon(x, y, polygon) {
    let inside = false;
    for (let i = 0, j = polygon.length - 1; i < polygon.length; j = i++) {
      const [xi, yi] = polygon[i];
      const [xj, yj] = polygon[j];
      if ((yi > y) !== (yj > y) && x < ((xj - xi) * (y - yi)) / (yj - yi) + xi) inside = !inside;
    }
    return inside;
  }

  const boxesOverlap = (a, b) => a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h;

  // The name, then shorter and shorter cuts of it ending in an ellipsis, down to three characters.
  function labelCandidates(name) {
    const out = [name];
    for (let n = name.length - 1; n >= 3; n--) out.push(`${name.slice(0, n).trimEnd()}…`);
    return out;
  }

  // Room labels at a fixed size on screen, biggest rooms first: each one at the first of its cuts and positions
  // that lies inside its room and clear of the labels placed before it, else left out (the room's tooltip names it).
  function layoutLabels(view, scale) {
    const layer = view.layers.labels;
    layer.replaceChildren();
    const font = LABEL_FONT_PX / scale;
    const pad = LABEL_PAD_PX / scale;
    const placed = [];
    const rooms = view.floor.rooms.filter((r) => r.outline.length >= 3)
      .sort((a, b) => num(b.numNodes) - num(a.numNodes));
    for (const room of rooms) {
      const polygon = room.outline.map((p) => [num(p.x), -num(p.y)]);
      const box = placeLabel(layer, room, polygon, font, pad, placed);
      if (box) placed.push(box);
    }
  }

  function placeLabel(layer, room, polygon, font, pad, placed) {
    const ax = num(room.labelAnchor && room.labelAnchor.x);
    const ay = -num(room.labelAnchor && room.labelAnchor.y);
    const text = svgEl('text', {
      class: 'room-label', 'data-room-id': room.roomId, x: ax, y: ay, 'font-size': font,
      'stroke-width': 3 * pad, 'text-anchor': 'middle', 'dominant-baseline': 'central',
    }, layer);
    const content = document.createTextNode('');
    text.appendChild(content);
    svgEl('title', {}, text).textContent = `${room.name} — room_${room.roomId}`;
    for (const candidate of labelCandidates(room.name)) {
      content.data = candidate;
      for (const dy of [0, -1.4 * font, 1.4 * font]) {
        text.setAttribute('y', ay + dy);
        const b = text.getBBox();
        const box = { x: b.x - pad, y: b.y - pad, w: b.width + 2 * pad, h: b.height + 2 * pad };
        if (boxInsidePolygon(box, polygon) && !placed.some((p) => boxesOverlap(p, box))) return box;
      }
    }
    text.remove();
    return null;
  }

  // ---- missions -------------------------------------------------------------------------------------------------

  function missionMode() {
    return document.querySelector('input[name="mission-mode"]:checked').value;
  }

  function onModeChange() {
    const formula = missionMode() === 'formula';
    $('formula-syntax').disabled = !formula;
    $('mission-submit').textContent = formula ? 'Compile' : 'Translate';
    $('mission-input').placeholder = formula ? 'F (enter(room_3) & F reach(object_14))'
      : 'go to the kitchen, then sit on a chair';
  }

  async function submitMission(event) {
    event.preventDefault();
    if (!state.sceneId) return showMessage('Choose a scene first.');
    const input = $('mission-input').value.trim();
    if (!input) return showMessage('Type a mission first.');
    const formula = missionMode() === 'formula';
    const request = { sceneId: state.sceneId };
    const missionId = $('mission-id').value.trim();
    if (missionId) request.missionId = missionId;
    if (formula) Object.assign(request, { formula: input, syntax: $('formula-syntax').value });
    else request.text = input;
    $('mission-submit').disabled = true;
    $('mission-info').textContent = formula ? 'Compiling…' : 'Translating through the LLM…';
    try {
      const mission = await call(formula ? 'CompileMission' : 'TranslateMission', request);
      stopPlan();
      clearPlan();
      setMission(mission);
      showMessage('', 'note');
    } catch (err) {
      setMission(null);
      showMissionError(err, formula);
    } finally {
      $('mission-submit').disabled = false;
    }
  }

  function showMissionError(err, formula) {
    const box = $('mission-info');
    box.replaceChildren();
    let text = `${formula ? 'CompileMission' : 'TranslateMission'} failed — ${err.message}`;
    if (!formula && err.status === 'FAILED_PRECONDITION') {
      text = `This server has no LLM configured, so it cannot translate text (start it with --llm-base-url). ` +
        `Write the mission as a formula instead. The server said: ${err.serverMessage}`;
    }
    box.appendChild(htmlEl('p', text, 'error-text'));
    showMessage(text);
  }

  function setMission(mission) {
    state.mission = mission;
    const box = $('mission-info');
    box.replaceChildren();
    $('remaining').replaceChildren();
    if (!mission) return;
    const match = /^Start:\s*(\d+)/m.exec(mission.automatonHoa || '');
    state.initialState = match ? Number(match[1]) : 0;
    const facts = document.createElement('dl');
    const fact = (k, v) => { facts.append(htmlEl('dt', k), htmlEl('dd', v)); };
    fact('mission', mission.missionId);
    fact('formula', mission.formulaInfix);
    fact('states', `${mission.automatonStates}${mission.coSafe ? ' (co-safe)' : ''}`);
    fact('propositions', withNames((mission.propositions || []).join(', ')));
    box.appendChild(facts);
    if ((mission.attempts || []).length) box.appendChild(attemptList(mission.attempts));
    (mission.remainingMission || []).forEach((text, q) => {
      const li = htmlEl('li', `q${q}: ${withNames(text)}`);
      li.dataset.state = String(q);
      $('remaining').appendChild(li);
    });
    highlightState(state.path.length ? num(state.path[state.waypoint].state) : state.initialState);
  }

  function attemptList(attempts) {
    const list = htmlEl('ol', undefined, 'attempts');
    for (const a of attempts) {
      list.appendChild(htmlEl('li', `${a.accepted ? 'accepted' : 'rejected'} (${a.stage}): ${a.candidate}` +
        (a.accepted ? '' : ` — ${a.verdict}`)));
    }
    return list;
  }

  function highlightState(q) {
    for (const li of $('remaining').children) li.classList.toggle('current', li.dataset.state === String(q));
  }

  // ---- plans ----------------------------------------------------------------------------------------------------

  function setStatus(status, text) {
    const el = $('plan-status');
    el.dataset.status = status;
    el.textContent = text;
  }

  function stopPlan() {
    if (state.plan && state.plan.controller) state.plan.controller.abort();
  }

  function clearPlan() {
    state.plan = null;
    state.path = [];
    state.waypoint = 0;
    for (const view of state.views.values()) {
      view.layers.paths.replaceChildren();
      view.layers.markers.replaceChildren();
      view.tab.classList.remove('on-path');
    }
    $('plot').replaceChildren();
    $('rooms-entered').replaceChildren();
    $('waypoint').disabled = true;
    $('waypoint').max = 0;
    $('waypoint-info').textContent = '';
    delete $('plan-status').dataset.final;
    highlightState(state.initialState);
  }

  function planFromClick(view, clientX, clientY) {
    if (!state.mission) {
      showMessage('Compile or translate a mission first; then click the start on the map.');
      return;
    }
    const at = clientToMap(view, clientX, clientY);
    startPlan(view, { x: at.x, y: at.y, z: num(view.floor.z) });
  }

  async function startPlan(view, position) {
    stopPlan();
    clearPlan();
    const plan = { controller: new AbortController(), updates: [], start: position, floorId: view.floor.floorId };
    state.plan = plan;
    marker(view, position, 'start', 6, `start (${fmtNumber(position.x)}, ${fmtNumber(position.y)})`);
    $('stop').disabled = false;
    setStatus('running', 'Planning…');
    const request = {
      sceneId: state.sceneId, missionId: state.mission.missionId, startPosition: position,
      config: $('config').value, timeLimitS: Number($('time-limit').value) || 0,
    };
    try {
      const response = await fetch('/v1/Plan', {
        method: 'POST', headers: requestHeaders(), body: JSON.stringify(request), signal: plan.controller.signal,
      });
      const type = response.headers.get('Content-Type') || '';
      if (!response.ok || !type.startsWith('text/event-stream')) throw await errorOf(response);
      await readServerSentEvents(response.body, (name, data) => onPlanEvent(plan, name, data));
    } catch (err) {
      if (state.plan !== plan) return;
      if (err.name === 'AbortError') finishPlan(plan, 'CANCELLED', 'Stopped: the plan was cancelled.');
      else finishPlan(plan, 'error', `Plan failed — ${err.message}`);
    } finally {
      if (state.plan === plan) $('stop').disabled = true;
    }
  }

  function finishPlan(plan, status, text) {
    setStatus(status, text);
    $('plan-status').dataset.final = 'true';
    plan.controller = null;
  }

  function onPlanEvent(plan, name, data) {
    if (state.plan !== plan) return;
    const json = JSON.parse(data);
    if (name === 'update') onPlanUpdate(plan, json);
    if (name === 'end') onPlanEnd(plan, json);
  }

  function onPlanUpdate(plan, update) {
    plan.updates.push(update);
    const status = update.status || 'IMPROVED';
    const parts = [`${status} · iteration ${update.iteration}`];
    if ((update.path || []).length) {
      parts.push(`cost ${fmtNumber(num(update.cost))} m`, `bound ${fmtNumber(num(update.suboptimalityBound))}`);
      drawPath(update);
    }
    parts.push(`${fmtNumber(num(update.elapsedS))} s`, `${fmtInt(update.expansions)} expansions`);
    if (update.message) parts.push(update.message);
    plan.summary = parts.slice(1).join(' · ');
    setStatus(status, parts.join(' · '));
    drawPlot(plan.updates);
  }

  function onPlanEnd(plan, end) {
    const last = plan.updates[plan.updates.length - 1];
    if (num(end.code) !== 0) {
      finishPlan(plan, 'error', `Plan failed — ${end.status}: ${withNames(end.message || '')}`);
      return;
    }
    const status = last ? last.status : 'PLAN_STATUS_UNSPECIFIED';
    finishPlan(plan, status, `${status} · ${plan.summary || 'no update'}`);
  }

  // ---- paths on the floors ---------------------------------------------------------------------------------------

  function waypointOf(w) {
    const p = w.position || {};
    return {
      node: w.node, x: num(p.x), y: num(p.y), floorId: String(w.floorId), roomId: String(w.roomId),
      roomName: w.roomName || '', state: num(w.automatonState),
    };
  }

  // The path's stretches on `floorId`: runs of consecutive waypoints there.
  function runsOn(waypoints, floorId) {
    const runs = [];
    let run = null;
    for (const w of waypoints) {
      if (w.floorId !== floorId) { run = null; continue; }
      if (!run) runs.push(run = []);
      run.push(w);
    }
    return runs;
  }

  function drawPath(update) {
    const waypoints = update.path.map(waypointOf);
    state.path = waypoints;
    for (const view of state.views.values()) {
      ageOldPaths(view.layers.paths);
      const group = svgEl('g', { class: 'plan-path current', 'data-iteration': update.iteration }, view.layers.paths);
      const runs = runsOn(waypoints, view.floor.floorId);
      for (const run of runs) {
        svgEl('polyline', {
          class: 'path-line', 'vector-effect': 'non-scaling-stroke',
          points: run.map((w) => `${w.x},${-w.y}`).join(' '),
        }, group);
      }
      view.tab.classList.toggle('on-path', runs.length > 0);
      drawPathMarkers(view, waypoints, runs);
    }
    listRoomsEntered(waypoints);
    setWaypointRange(waypoints.length);
  }

  function ageOldPaths(layer) {
    const groups = [...layer.querySelectorAll('g.plan-path')];
    groups.forEach((g, i) => {
      const age = groups.length - i;
      if (age > OLD_PATHS_KEPT) return g.remove();
      g.setAttribute('class', 'plan-path old');
      g.setAttribute('opacity', String(0.65 - (0.5 * age) / OLD_PATHS_KEPT));
    });
  }

  function marker(view, at, kind, px, title) {
    const el = svgEl('circle', {
      class: `marker ${kind} px-sized`, 'data-px': px, cx: at.x, cy: -at.y, r: px / (pixelsPerMetre(view) || 1),
      'vector-effect': 'non-scaling-stroke',
    }, view.layers.markers);
    svgEl('title', {}, el).textContent = title;
    return el;
  }

  // End of the path, and where it leaves or reaches this floor (stairs).
  function drawPathMarkers(view, waypoints, runs) {
    for (const el of view.layers.markers.querySelectorAll('.goal, .stairs')) el.remove();
    const last = waypoints[waypoints.length - 1];
    runs.forEach((run) => {
      const first = run[0];
      const end = run[run.length - 1];
      const before = waypoints[waypoints.indexOf(first) - 1];
      const after = waypoints[waypoints.indexOf(end) + 1];
      if (before) marker(view, first, 'stairs', 5, `from ${floorName(before.floorId)}`);
      if (after) marker(view, end, 'stairs', 5, `to ${floorName(after.floorId)}`);
    });
    if (last && last.floorId === view.floor.floorId) marker(view, last, 'goal', 6, 'end of the path');
    const here = view.layers.markers.querySelector('.here');
    if (here) view.layers.markers.appendChild(here);  // on top
  }

  function listRoomsEntered(waypoints) {
    const list = $('rooms-entered');
    list.replaceChildren();
    let previous = null;
    waypoints.forEach((w, i) => {
      if (w.roomId === previous) return;
      previous = w.roomId;
      if (w.roomId === '0') return;
      const li = htmlEl('li', w.roomName || `room_${w.roomId}`);
      li.dataset.index = String(i);
      li.dataset.roomId = w.roomId;
      li.title = `room_${w.roomId}, waypoint ${i}`;
      li.appendChild(htmlEl('span', ` · ${floorName(w.floorId)}`, 'floor'));
      li.addEventListener('click', () => setWaypoint(i, true));
      list.appendChild(li);
    });
  }

  function setWaypointRange(count) {
    const slider = $('waypoint');
    slider.max = Math.max(count - 1, 0);
    slider.disabled = count === 0;
    setWaypoint(Math.min(state.waypoint, Math.max(count - 1, 0)), false);
  }

  function setWaypoint(index, follow) {
    const w = state.path[index];
    state.waypoint = index;
    $('waypoint').value = index;
    if (!w) return;
    if (follow && w.floorId !== state.activeFloor) showFloor(w.floorId);
    for (const view of state.views.values()) {
      const old = view.layers.markers.querySelector('.here');
      if (old) old.remove();
      if (view.floor.floorId === w.floorId) marker(view, w, 'here', 9, `waypoint ${index}`);
    }
    const room = w.roomId === '0' ? 'in no room' : `${w.roomName || 'room'} (room_${w.roomId})`;
    $('waypoint-info').textContent = `Waypoint ${index} of ${state.path.length - 1}: node ${w.node}, ${room}, ` +
      `${floorName(w.floorId)}, automaton state q${w.state}.`;
    highlightState(w.state);
    let current = null;
    for (const li of $('rooms-entered').children) if (num(li.dataset.index) <= index) current = li;
    for (const li of $('rooms-entered').children) li.classList.toggle('current', li === current);
  }

  // ---- the cost plot --------------------------------------------------------------------------------------------

  function niceTicks(lo, hi, count) {
    const span = hi - lo || Math.abs(hi) || 1;
    const step0 = span / count;
    const mag = 10 ** Math.floor(Math.log10(step0));
    const step = [1, 2, 5, 10].map((m) => m * mag).find((s) => s >= step0) || step0;
    const ticks = [];
    for (let t = Math.ceil(lo / step) * step; t <= hi + step * 1e-9; t += step) ticks.push(Number(t.toPrecision(12)));
    return ticks;
  }

  // Cost and its proven lower bound cost / suboptimality_bound against elapsed_s.
  function plotPoints(updates) {
    return updates.filter((u) => (u.path || []).length && Number.isFinite(num(u.cost))).map((u) => {
      const cost = num(u.cost);
      const bound = num(u.suboptimalityBound);
      return { t: num(u.elapsedS), cost, lower: bound >= 1 && Number.isFinite(bound) ? cost / bound : null };
    });
  }

  function drawPlot(updates) {
    const svg = $('plot');
    svg.replaceChildren();
    const points = plotPoints(updates);
    const frame = { left: 46, right: 312, top: 22, bottom: 172 };
    if (!points.length) {
      svgEl('text', { x: 160, y: 100, 'text-anchor': 'middle' }, svg).textContent = 'no path yet';
      return;
    }
    const tMax = Math.max(...points.map((p) => p.t), 1e-3) * 1.05;
    const values = points.flatMap((p) => (p.lower === null ? [p.cost] : [p.cost, p.lower]));
    let lo = Math.min(...values);
    let hi = Math.max(...values);
    const margin = (hi - lo) * 0.08 || Math.max(Math.abs(hi) * 0.05, 1);
    lo -= margin;
    hi += margin;
    const sx = (t) => frame.left + (t / tMax) * (frame.right - frame.left);
    const sy = (v) => frame.bottom - ((v - lo) / (hi - lo)) * (frame.bottom - frame.top);
    drawAxes(svg, frame, niceTicks(0, tMax, 4).filter((t) => t <= tMax), niceTicks(lo, hi, 4), sx, sy);
    drawSeries(svg, points.filter((p) => p.lower !== null).map((p) => [sx(p.t), sy(p.lower)]), 'bound');
    drawSeries(svg, points.map((p) => [sx(p.t), sy(p.cost)]), 'cost');  // on top: at the optimum they meet
    drawPlotLegend(svg);
  }

  function drawAxes(svg, frame, xTicks, yTicks, sx, sy) {
    for (const v of yTicks) {
      const y = sy(v);
      if (y < frame.top - 0.5 || y > frame.bottom + 0.5) continue;
      svgEl('line', { class: 'grid', x1: frame.left, x2: frame.right, y1: y, y2: y }, svg);
      svgEl('text', { x: frame.left - 4, y: y + 3, 'text-anchor': 'end' }, svg).textContent = fmtNumber(v, 2);
    }
    for (const t of xTicks) {
      const x = sx(t);
      svgEl('line', { class: 'grid', x1: x, x2: x, y1: frame.top, y2: frame.bottom }, svg);
      svgEl('text', { x, y: frame.bottom + 12, 'text-anchor': 'middle' }, svg).textContent = fmtNumber(t, 2);
    }
    svgEl('line', { class: 'axis', x1: frame.left, x2: frame.right, y1: frame.bottom, y2: frame.bottom }, svg);
    svgEl('line', { class: 'axis', x1: frame.left, x2: frame.left, y1: frame.top, y2: frame.bottom }, svg);
    svgEl('text', { x: (frame.left + frame.right) / 2, y: 196, 'text-anchor': 'middle' }, svg).textContent =
      'elapsed (s)';
    svgEl('text', { x: 4, y: 12 }, svg).textContent = 'cost (m)';
  }

  function drawSeries(svg, xy, kind) {
    if (!xy.length) return;
    svgEl('polyline', { class: `series ${kind}`, points: xy.map(([x, y]) => `${x},${y}`).join(' ') }, svg);
    const r = kind === 'bound' ? 4 : 2.5;  // the bound's rings stay visible around the cost's dots where they meet
    for (const [x, y] of xy) svgEl('circle', { class: `plot-point ${kind}`, cx: x, cy: y, r }, svg);
  }

  function drawPlotLegend(svg) {
    const entries = [['cost', 'cost', 150], ['bound', 'lower bound', 215]];
    for (const [kind, label, x] of entries) {
      svgEl('line', { class: `series ${kind}`, x1: x, x2: x + 14, y1: 9, y2: 9 }, svg);
      svgEl('text', { class: 'legend-text', x: x + 18, y: 12 }, svg).textContent = label;
    }
  }

  // ---- start ----------------------------------------------------------------------------------------------------

  function setUpControls() {
    const token = $('token');
    token.value = sessionStorage.getItem(TOKEN_KEY) || '';
    token.addEventListener('input', () => {
      if (token.value.trim()) sessionStorage.setItem(TOKEN_KEY, token.value.trim());
      else sessionStorage.removeItem(TOKEN_KEY);
    });
    const listScenes = () => refreshScenes().catch((err) => showMessage(`ListScenes failed — ${err.message}`));
    token.addEventListener('change', listScenes);
    for (const name of CONFIGS) $('config').appendChild(new Option(name, name));
    $('config').value = 'NO_LLM';
    $('scene-select').addEventListener('change', (e) => chooseScene(e.target.value));
    $('scene-refresh').addEventListener('click', listScenes);
    $('load-form').addEventListener('submit', loadScenePath);
    $('mission-form').addEventListener('submit', submitMission);
    for (const radio of document.querySelectorAll('input[name="mission-mode"]')) {
      radio.addEventListener('change', onModeChange);
    }
    $('stop').addEventListener('click', stopPlan);
    $('waypoint').addEventListener('input', (e) => setWaypoint(Number(e.target.value), true));
    $('fit').addEventListener('click', () => {
      const view = state.views.get(state.activeFloor);
      if (view) fitView(view);
    });
    window.addEventListener('resize', () => {
      const view = state.views.get(state.activeFloor);
      if (view) applyViewBox(view);
    });
    onModeChange();
  }

  setUpControls();
  refreshScenes().catch((err) => {
    const hint = err.httpStatus === 401 ? ' The server needs a token: type it above.' : '';
    showMessage(`ListScenes failed — ${err.message}.${hint}`);
  });
})();
