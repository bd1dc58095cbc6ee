// The ESNI page: one WebSocket, a map canvas redrawn from what changed, talk and tasks.
// The protocol is in esni_web/server.py and the map messages in esni_web/map_view.py.
'use strict';

const UNKNOWN = 0, FREE = 1, WALL = 2, FURNITURE = 3, CLOSED_DOOR = 4, SECTION_BASE = 16;
const SAMPLE_RATE = 16000;

// What the page knows; tests and the benchmark read it (window.esni).
const esni = {
  connected: false,
  grid: null,        // {width, height, resolution, origin, codes: Uint8Array}
  rooms: [],
  boundary: [],
  objects: [],
  robot: null,
  plan: [],
  trajectory: [],
  tasks: new Map(),
  palette: null,
  limits: null,
  draws: 0,
  drawMs: [],        // how long each drawing took [ms], the last 100
  onDrawn: null,     // called once after the next drawing (the benchmark sets it)
  corrections: [],
  heard: [],         // what the speech node heard, newest last
};
window.esni = esni;

const $ = (id) => document.getElementById(id);
let socket = null;
let retryDelay = 500;
let drawPending = false;
let base = null;          // an offscreen canvas of one pixel per cell
let picking = null;       // {mode: 'split' | 'rename', points: []}

function decode(b64) {
  const text = atob(b64);
  const bytes = new Uint8Array(text.length);
  for (let i = 0; i < text.length; i++) bytes[i] = text.charCodeAt(i);
  return bytes;
}

function rgb(hex) {
  const n = parseInt(hex.slice(1), 16);
  return [(n >> 16) & 255, (n >> 8) & 255, n & 255];
}

// --- the connection -------------------------------------------------------------------

function connect() {
  const scheme = location.protocol === 'https:' ? 'wss:' : 'ws:';
  socket = new WebSocket(`${scheme}//${location.host}/ws`);
  socket.binaryType = 'arraybuffer';
  socket.onopen = () => {
    retryDelay = 500;
    esni.connected = true;
    $('connection').textContent = 'Connected to the robot.';
  };
  socket.onclose = () => {
    esni.connected = false;
    $('connection').textContent = 'Not connected to the robot: trying again…';
    setTimeout(connect, retryDelay);
    retryDelay = Math.min(retryDelay * 2, 10000);
  };
  socket.onmessage = (event) => handle(JSON.parse(event.data));
}

function send(message) {
  if (!socket || socket.readyState !== WebSocket.OPEN) {
    say('The page is not connected to the robot; please wait a moment.', 'error');
    return false;
  }
  socket.send(JSON.stringify(message));
  return true;
}

function handle(message) {
  switch (message.type) {
    case 'hello':
      esni.palette = message.palette;
      showLegend(message.palette);
      esni.limits = message.limits;
      esni.tasks.clear();
      message.tasks.forEach(showTask);
      if (!$('replies').children.length) {
        message.replies.forEach((text) => say(text, 'earlier'));
      }
      break;
    case 'grid': {
      esni.grid = {width: message.width, height: message.height,
                   resolution: message.resolution, origin: message.origin,
                   codes: decode(message.codes)};
      esni.trajectory = [];
      base = null;
      break;
    }
    case 'grid_diff': {
      const indices = new Uint32Array(decode(message.indices).buffer);
      const codes = decode(message.codes);
      indices.forEach((index, i) => { esni.grid.codes[index] = codes[i]; });
      break;
    }
    case 'rooms':
      esni.rooms = message.rooms;
      esni.boundary = message.boundary_points;
      fillRoomLists();
      break;
    case 'scene':
      esni.objects = message.objects;
      esni.robot = message.robot;
      esni.plan = message.plan;
      break;
    case 'trajectory':
      if (message.start === 0) esni.trajectory = [];
      // concat, not push(...): a long way would overflow the call stack.
      esni.trajectory = esni.trajectory.concat(message.cells);
      break;
    case 'task':
      showTask(message);
      break;
    case 'reply':
      say(message.text, 'reply');
      break;
    case 'heard':
      esni.heard.push(message);
      say(`I heard: “${message.text}”`, 'heard');
      break;
    case 'corrected':
      say(message.message, message.success ? 'reply' : 'error');
      showCorrections(message.corrections || []);
      break;
    case 'error':
      say(message.message, 'error');
      break;
  }
  if (['grid', 'grid_diff', 'rooms', 'scene', 'trajectory'].includes(message.type)) {
    scheduleDraw();
  }
}

// The map's marks in words, so that nothing on it is told by colour alone.
const LEGEND = [
  ['robot', 'the robot'], ['plan', 'where it is going'], ['trajectory', 'where it went'],
  ['movable', 'things it can carry'], ['furniture_marker', 'furniture'],
  ['boundary', 'doorways between rooms'], ['closed_door', 'a closed door'],
  ['wall', 'walls'], ['unknown', 'not seen yet'],
];

function showLegend(palette) {
  const list = $('legend');
  list.textContent = '';
  LEGEND.forEach(([key, words]) => {
    const item = document.createElement('li');
    const swatch = document.createElement('span');
    swatch.className = 'swatch';
    swatch.style.background = palette[key];
    item.append(swatch, words);
    list.append(item);
  });
}

// --- replies and tasks ----------------------------------------------------------------

function say(text, kind) {
  const line = document.createElement('p');
  line.className = kind;
  line.textContent = text;
  const log = $('replies');
  log.appendChild(line);
  while (log.children.length > 30) log.removeChild(log.firstChild);
  log.scrollTop = log.scrollHeight;
  // What the robot says and what went wrong are read aloud; the page's own hints are not.
  if ((kind === 'reply' || kind === 'error') && $('speak').checked &&
      'speechSynthesis' in window) {
    window.speechSynthesis.speak(new SpeechSynthesisUtterance(text));
  }
}

const STATE_WORDS = {
  ACCEPTED: 'waiting', STARTED: 'started', RUNNING: 'doing', SUCCEEDED: 'done',
  FAILED: 'failed', CANCELED: 'stopped', REFUSED: 'not done', ASKING: 'asking you',
};

function showTask(task) {
  esni.tasks.set(task.task_id, task);
  let item = document.getElementById(`task-${task.task_id}`);
  if (!item) {
    item = document.createElement('li');
    item.id = `task-${task.task_id}`;
    $('tasks').prepend(item);
    while ($('tasks').children.length > 20) $('tasks').removeChild($('tasks').lastChild);
  }
  item.dataset.state = task.state;
  item.textContent = '';
  const state = document.createElement('span');
  state.className = `state ${task.state}`;
  state.textContent = STATE_WORDS[task.state] || task.state;
  item.append(state, ` “${task.command}”`);
  const detail = task.final || task.state === 'ASKING' ? task.message :
    (task.current_step ? `step ${task.step_index + 1} of ${task.step_count}: ` +
                         task.current_step : '');
  if (detail) {
    const text = document.createElement('div');
    text.className = 'detail';
    text.textContent = detail;
    item.append(text);
  }
}

// --- the map --------------------------------------------------------------------------

function scheduleDraw() {
  if (drawPending) return;
  drawPending = true;
  requestAnimationFrame(draw);
}

function paintBase() {
  const grid = esni.grid;
  if (!base || base.width !== grid.width || base.height !== grid.height) {
    base = document.createElement('canvas');
    base.width = grid.width;
    base.height = grid.height;
  }
  const p = esni.palette;
  const colours = new Array(256).fill(rgb(p.unknown));
  colours[FREE] = rgb(p.free);
  colours[WALL] = rgb(p.wall);
  colours[FURNITURE] = rgb(p.furniture);
  colours[CLOSED_DOOR] = rgb(p.closed_door);
  for (let i = SECTION_BASE; i < 256; i++) colours[i] = rgb(p.free);
  esni.rooms.forEach((room) => { colours[SECTION_BASE + room.index] = rgb(room.colour); });
  const context = base.getContext('2d');
  const image = context.createImageData(grid.width, grid.height);
  const {width, height, codes} = grid;
  for (let y = 0; y < height; y++) {
    const row = (height - 1 - y) * width;   // row 0 of the map is the bottom one
    for (let x = 0; x < width; x++) {
      const c = colours[codes[y * width + x]];
      const o = 4 * (row + x);
      image.data[o] = c[0]; image.data[o + 1] = c[1]; image.data[o + 2] = c[2];
      image.data[o + 3] = 255;
    }
  }
  context.putImageData(image, 0, 0);
}

function draw() {
  drawPending = false;
  const grid = esni.grid;
  if (!grid || !esni.palette) return;
  const began = performance.now();
  paintBase();
  const canvas = $('map');
  const scale = window.devicePixelRatio || 1;
  const cssWidth = canvas.clientWidth || 600;
  canvas.style.aspectRatio = `${grid.width} / ${grid.height}`;
  canvas.width = Math.round(cssWidth * scale);
  canvas.height = Math.round(cssWidth * scale * grid.height / grid.width);
  const cell = canvas.width / grid.width;
  const at = ([x, y]) => [(x + 0.5) * cell, (grid.height - y - 0.5) * cell];
  const g = canvas.getContext('2d');
  g.imageSmoothingEnabled = false;
  g.drawImage(base, 0, 0, canvas.width, canvas.height);
  const p = esni.palette;
  g.fillStyle = p.boundary;
  esni.boundary.forEach((c) => {
    const [x, y] = at(c);
    g.fillRect(x - cell * 0.15, y - cell * 0.15, cell * 0.3, cell * 0.3);
  });
  // The last stretch of the way the robot went, faint: the whole of an exploration would
  // cover the map.
  g.globalAlpha = 0.5;
  line(g, esni.trajectory.slice(-400).map(at), p.trajectory, Math.max(1.5, cell * 0.2), [],
       1.5 * cell);
  g.globalAlpha = 1;
  line(g, esni.plan.map(at), p.plan, Math.max(2, cell * 0.3), [cell, cell * 0.6]);
  esni.objects.forEach((o) => {
    const [x, y] = at(o.cell);
    g.fillStyle = o.movable ? p.movable : p.furniture_marker;
    g.globalAlpha = o.note === 'gone' ? 0.35 : 1;
    if (o.movable) {
      g.beginPath(); g.arc(x, y, Math.max(3, cell * 0.4), 0, 2 * Math.PI); g.fill();
    } else {
      const s = Math.max(4, cell * 0.7);
      g.fillRect(x - s / 2, y - s / 2, s, s);
    }
    g.globalAlpha = 1;
  });
  g.font = `700 ${Math.max(12, Math.min(20, canvas.width / 45))}px system-ui, sans-serif`;
  g.textAlign = 'center';
  g.textBaseline = 'middle';
  g.lineWidth = 4;
  g.strokeStyle = '#ffffff';
  g.fillStyle = '#111111';
  esni.rooms.forEach((room) => {
    // A little above the room's deepest cell, where the robot stands when sent to the room.
    const [x, y] = at(room.anchor);
    g.strokeText(room.name, x, y - 1.3 * cell);
    g.fillText(room.name, x, y - 1.3 * cell);
  });
  if (esni.robot) {
    const [x, y] = at(esni.robot);
    const r = Math.max(6, cell * 0.6);
    g.beginPath(); g.arc(x, y, r + 2, 0, 2 * Math.PI); g.fillStyle = '#ffffff'; g.fill();
    g.beginPath(); g.arc(x, y, r, 0, 2 * Math.PI); g.fillStyle = p.robot; g.fill();
  }
  if (picking && picking.points.length) {
    g.fillStyle = '#000000';
    picking.points.forEach((c) => { const [x, y] = at(c); g.fillRect(x - 4, y - 4, 8, 8); });
  }
  describeMap();
  esni.draws += 1;
  esni.drawMs.push(performance.now() - began);
  if (esni.drawMs.length > 100) esni.drawMs.shift();
  if (esni.onDrawn) { const done = esni.onDrawn; esni.onDrawn = null; done(Date.now()); }
}

// A polyline; with ``gap``, a step longer than it is left out (poses the latched topic
// dropped while the robot drove fast), not drawn as a line through walls.
function line(g, points, colour, width, dash, gap = Infinity) {
  if (points.length < 2) return;
  g.beginPath();
  g.moveTo(...points[0]);
  points.slice(1).forEach((pt, i) => {
    const [x, y] = points[i];
    if (Math.hypot(pt[0] - x, pt[1] - y) > gap) g.moveTo(...pt); else g.lineTo(...pt);
  });
  g.strokeStyle = colour;
  g.lineWidth = width;
  g.setLineDash(dash);
  g.lineJoin = 'round';
  g.stroke();
  g.setLineDash([]);
}

function roomAt(cell) {
  const grid = esni.grid;
  const code = grid.codes[cell[1] * grid.width + cell[0]];
  return esni.rooms.find((room) => SECTION_BASE + room.index === code) || null;
}

function describeMap() {
  const names = esni.rooms.map((room) => room.name);
  let text = names.length ? `Rooms found: ${names.join(', ')}.` : 'No rooms found yet.';
  if (esni.robot) {
    const room = roomAt(esni.robot);
    text = `The robot is ${room ? 'in ' + room.name : 'between rooms'}. ` + text;
  }
  $('map').setAttribute('aria-label', text);
  $('map-summary').textContent = text;
}

// The map cell under a click, and its centre in metres (frame map) for the server.
function cellOf(event) {
  const canvas = $('map');
  const box = canvas.getBoundingClientRect();
  const grid = esni.grid;
  const x = Math.floor((event.clientX - box.left) / box.width * grid.width);
  const y = grid.height - 1 - Math.floor((event.clientY - box.top) / box.height * grid.height);
  return [Math.min(Math.max(x, 0), grid.width - 1), Math.min(Math.max(y, 0), grid.height - 1)];
}

function metres([x, y]) {
  const grid = esni.grid;
  return [grid.origin[0] + (x + 0.5) * grid.resolution,
          grid.origin[1] + (y + 0.5) * grid.resolution];
}

// --- corrections ----------------------------------------------------------------------

function fillRoomLists() {
  document.querySelectorAll('select.room-list').forEach((select) => {
    const chosen = select.value;
    select.textContent = '';
    esni.rooms.forEach((room) => {
      const option = document.createElement('option');
      option.value = room.section;
      option.textContent = room.name;
      select.append(option);
    });
    if (esni.rooms.some((room) => room.section === chosen)) select.value = chosen;
  });
}

function roomPoint(section) {
  const room = esni.rooms.find((r) => r.section === section);
  return room ? metres(room.anchor) : null;
}

function showCorrections(list) {
  esni.corrections = list;
  const ul = $('correction-list');
  ul.textContent = '';
  list.forEach((text) => {
    const li = document.createElement('li');
    li.textContent = text;
    ul.append(li);
  });
}

function setUpCorrections() {
  $('rename-form').addEventListener('submit', (event) => {
    event.preventDefault();
    const point = roomPoint($('rename-room').value);
    const name = $('rename-name').value.trim();
    if (!point || !name) {
      say('Choose a room and type its new name first.', 'error');
      return;
    }
    send({type: 'correct', action: 'rename', points: [point], name});
  });
  $('merge-form').addEventListener('submit', (event) => {
    event.preventDefault();
    const a = roomPoint($('merge-a').value), b = roomPoint($('merge-b').value);
    if (!a || !b || $('merge-a').value === $('merge-b').value) {
      say('Choose two different rooms to merge.', 'error');
      return;
    }
    send({type: 'correct', action: 'merge', points: [a, b], name: ''});
  });
  $('split').addEventListener('click', () => {
    picking = {mode: 'split', points: []};
    $('map').classList.add('picking');
    say('Click two points on the map: the line between them splits the room.', 'help');
  });
  $('corrections').addEventListener('toggle', () => {
    if ($('corrections').open) send({type: 'correct', action: 'list', points: [], name: ''});
  });
  $('undo').addEventListener('click', () => send({type: 'correct', action: 'undo',
                                                  points: [], name: ''}));
  $('map').addEventListener('click', (event) => {
    if (!esni.grid) return;
    const cell = cellOf(event);
    if (picking && picking.mode === 'split') {
      picking.points.push(cell);
      if (picking.points.length === 2) {
        send({type: 'correct', action: 'split', points: picking.points.map(metres), name: ''});
        picking = null;
        $('map').classList.remove('picking');
      }
      scheduleDraw();
      return;
    }
    const room = roomAt(cell);
    if (room) {
      $('corrections').open = true;
      $('rename-room').value = room.section;
      $('rename-name').focus();
    }
  });
}

// --- talking --------------------------------------------------------------------------

function setUpTalk() {
  $('command-form').addEventListener('submit', (event) => {
    event.preventDefault();
    const text = $('command').value.trim();
    if (text && send({type: 'command', text})) $('command').value = '';
  });
  $('command').addEventListener('keydown', (event) => {
    if (event.key === 'Enter' && !event.shiftKey) {
      event.preventDefault();
      $('command-form').requestSubmit();
    }
  });
  $('cancel').addEventListener('click', () => send({type: 'cancel'}));
  // Hold to talk with a pointer or Space/Enter; a click that comes from no pointer (a screen
  // reader, a switch) starts talking, and the next one stops.
  const button = $('talk-button');
  let handled = -1e9;  // when a pointer or key last pressed or let go [ms]
  const mark = () => { handled = performance.now(); };
  button.addEventListener('pointerdown', (event) => {
    event.preventDefault();
    mark();
    try {
      button.setPointerCapture(event.pointerId);  // let go outside the button still counts
    } catch (error) { /* a pointer the browser does not track: nothing to capture */ }
    startTalking();
  });
  for (const name of ['pointerup', 'pointercancel', 'lostpointercapture']) {
    button.addEventListener(name, () => { mark(); stopTalking(); });
  }
  button.addEventListener('keydown', (event) => {
    if ((event.key === ' ' || event.key === 'Enter') && !event.repeat) {
      event.preventDefault();
      mark();
      startTalking();
    }
  });
  button.addEventListener('keyup', (event) => {
    if (event.key === ' ' || event.key === 'Enter') {
      event.preventDefault();
      mark();
      stopTalking();
    }
  });
  button.addEventListener('click', (event) => {
    if (performance.now() - handled < 1000) return;  // the same press, handled above
    if (talking) stopTalking(); else startTalking();
  });
}

let microphone = null;   // {stream, context, source, processor}, once it is open
let talking = false;     // the button is held (or was clicked on)

async function startTalking() {
  if (talking) return;
  talking = true;
  if ('speechSynthesis' in window) window.speechSynthesis.cancel();  // not heard back
  const button = $('talk-button');
  button.setAttribute('aria-pressed', 'true');
  button.textContent = 'Listening… let go when done';
  let stream;
  try {
    stream = await navigator.mediaDevices.getUserMedia({audio: {channelCount: 1}});
  } catch (error) {
    say(`The microphone cannot be used: ${error.message}. You can type instead.`, 'error');
    talking = false;
    resetTalkButton();
    return;
  }
  if (!talking) {  // let go while the browser was still opening the microphone
    stream.getTracks().forEach((track) => track.stop());
    return;
  }
  const context = new AudioContext({sampleRate: SAMPLE_RATE});
  const source = context.createMediaStreamSource(stream);
  // 2048 samples: 128 ms a block at 16 kHz.
  const processor = context.createScriptProcessor(2048, 1, 1);
  processor.onaudioprocess = (event) => {
    const samples = event.inputBuffer.getChannelData(0);
    const pcm = new Int16Array(samples.length);
    for (let i = 0; i < samples.length; i++) {
      pcm[i] = Math.max(-32768, Math.min(32767, Math.round(samples[i] * 32767)));
    }
    if (socket && socket.readyState === WebSocket.OPEN) socket.send(pcm.buffer);
  };
  source.connect(processor);
  processor.connect(context.destination);
  microphone = {stream, context, source, processor};
  send({type: 'audio_start'});
}

function stopTalking() {
  if (!talking) return;
  talking = false;
  resetTalkButton();
  if (!microphone) return;  // still opening: startTalking closes it when it is open
  const {stream, context, source, processor} = microphone;
  microphone = null;
  processor.disconnect();
  source.disconnect();
  stream.getTracks().forEach((track) => track.stop());
  context.close();
  send({type: 'audio_end'});
}

function resetTalkButton() {
  const button = $('talk-button');
  button.setAttribute('aria-pressed', 'false');
  button.textContent = 'Hold to talk';
}

window.addEventListener('resize', scheduleDraw);
document.addEventListener('DOMContentLoaded', () => {
  setUpTalk();
  setUpCorrections();
  connect();
});
