// The dive replay: a time slider over one simulated whole dive (layers "track" and
// "relocation" of simulate --dive). The vehicle moves along each flown leg at the dive's speed
// (speed_mps), then along the relocation to the next leg's start (drawn at the same speed: the
// layers do not time it), with its sonar sector on the legs and each detection marked when it
// happens. The state is readable from the page: window.revisitViewer.replay.state().
(function (root) {
  'use strict';

  const R = root.Revisit;
  const RAD = Math.PI / 180;

  function length(coords) {
    let s = 0;
    for (let i = 1; i < coords.length; ++i) s += Math.hypot(coords[i][0] - coords[i - 1][0], coords[i][1] - coords[i - 1][1]);
    return s;
  }

  /** The point at arc length `s` along a polyline, and the direction there (radians, from East). */
  function along(coords, s) {
    for (let i = 1; i < coords.length; ++i) {
      const a = coords[i - 1], b = coords[i];
      const d = Math.hypot(b[0] - a[0], b[1] - a[1]);
      if (s <= d || i === coords.length - 1) {
        const t = d === 0 ? 0 : Math.max(0, Math.min(1, s / d));
        return { at: [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])], direction: Math.atan2(b[1] - a[1], b[0] - a[0]) };
      }
      s -= d;
    }
    return { at: coords[0].slice(), direction: 0 };
  }

  /** Compass degrees (clockwise from North) of a direction given in radians from East. */
  function compass(direction) {
    const h = 90 - direction / RAD;
    return ((h % 360) + 360) % 360;
  }

  /**
   * The dives of the track and relocation features, by dive number: {dive, speed, bias,
   * failed, failure, segments: [{kind: "leg"|"relocation", leg, from, to, label, coords, t0, t1}],
   * duration}. A leg's relocation follows it (its `to` is the leg's goal).
   */
  function timelines(tracks, relocations) {
    const dives = new Map();
    (tracks || []).forEach(function (f) {
      const p = f.properties;
      if (!dives.has(p.dive)) dives.set(p.dive, { dive: p.dive, speed: p.speed_mps, bias: p.bias_deg, legs: [], relocations: [] });
      dives.get(p.dive).legs.push(f);
    });
    (relocations || []).forEach(function (f) {
      const d = dives.get(f.properties.dive);
      if (d) d.relocations.push(f);
    });
    const out = [];
    dives.forEach(function (d) {
      d.legs.sort(function (a, b) { return a.properties.leg - b.properties.leg; });
      const segments = [];
      let t = 0;
      const speed = d.speed > 0 ? d.speed : 1;
      const pending = d.relocations.slice();  // in the order written, each used once
      d.legs.forEach(function (f, k) {
        const p = f.properties;
        const c = f.geometry.coordinates;
        const t1 = t + length(c) / speed;
        // The course flown: the commanded compass heading (clockwise) less the dive's compass
        // bias, which simulate writes counter-clockwise like its internal angles. It is the
        // track's direction, and holds also for a track of length 0 (a detection at once).
        segments.push({ kind: 'leg', leg: p.leg, from: p.from, to: p.to, course: p.heading_deg - p.bias_deg, label: p.label,
          failure: p.failure, coords: c, t0: t, t1: t1 });
        t = t1;
        const i = k + 1 < d.legs.length ? pending.findIndex(function (x) { return x.properties.to === p.to; }) : -1;
        if (i >= 0) {
          const r = pending.splice(i, 1)[0];
          const rt1 = t + length(r.geometry.coordinates) / speed;
          segments.push({ kind: 'relocation', leg: p.leg, from: p.to, to: p.to, coords: r.geometry.coordinates, t0: t, t1: rt1 });
          t = rt1;
        }
      });
      const failed = d.legs.find(function (f) { return f.properties.label === 'failure'; });
      out.push({ dive: d.dive, speed: speed, bias: d.bias, failed: !!failed,
        failure: failed ? failed.properties.failure : undefined, segments: segments, duration: t });
    });
    return out.sort(function (a, b) { return a.dive - b.dive; });
  }

  /** The vehicle at time `t` (s) of a dive: {at, course_deg, phase, segment}. */
  function stateAt(dive, t) {
    const segs = dive.segments;
    if (!segs.length) return null;
    let s = segs[segs.length - 1];
    for (let i = 0; i < segs.length; ++i) {
      if (t <= segs[i].t1) { s = segs[i]; break; }
    }
    const dt = Math.max(0, Math.min(t, s.t1) - s.t0);
    const a = along(s.coords, dt * dive.speed);
    const course = s.kind === 'leg' && Number.isFinite(s.course) ? ((s.course % 360) + 360) % 360 : compass(a.direction);
    return { at: a.at, course_deg: course, phase: t >= dive.duration ? 'end' : s.kind, segment: s };
  }

  /**
   * The sonar for the sector: `known` ({range_min_m, range_max_m, half_aperture_deg}) when a
   * layer file carries the map's sensor ("revisit:sensor"); else estimated from what the layers
   * hold: the ranges from the A2D rings of the point landmarks (an annulus range_min..range_max
   * around a landmark without position error) and the half aperture as the largest bearing of a
   * planned goal off the course at a successful detection (a lower bound).
   */
  function sonarOf(known, byLayer, dives) {
    if (known) return Object.assign({ estimated: false }, known);
    const points = new Map();
    (byLayer.landmark || []).forEach(function (f) {
      if (f.geometry.type === 'Point') points.set(f.properties.landmark_id, f.geometry.coordinates);
    });
    let rMin = 0, rMax = Infinity;
    (byLayer.a2d || []).forEach(function (f) {
      const c = points.get(f.properties.landmark_id);
      if (!c || f.properties.side !== 'outer' || f.geometry.type !== 'MultiPolygon') return;
      f.geometry.coordinates.forEach(function (poly) {
        const far = Math.max.apply(null, poly[0].map(function (q) { return Math.hypot(q[0] - c[0], q[1] - c[1]); }));
        rMax = Math.min(rMax, far);
        poly.slice(1).forEach(function (hole) {
          rMin = Math.max(rMin, Math.min.apply(null, hole.map(function (q) { return Math.hypot(q[0] - c[0], q[1] - c[1]); })));
        });
      });
    });
    let half = 0, farthest = 0;
    dives.forEach(function (d) {
      d.segments.forEach(function (s) {
        const goal = points.get(s.to);
        if (s.kind !== 'leg' || s.label !== 'ok' || !goal || !Number.isFinite(s.course)) return;
        const end = s.coords[s.coords.length - 1];
        const course = (90 - s.course) * RAD;
        const bearing = Math.atan2(goal[1] - end[1], goal[0] - end[0]);
        const off = Math.abs(Math.atan2(Math.sin(bearing - course), Math.cos(bearing - course))) / RAD;
        half = Math.max(half, off);
        farthest = Math.max(farthest, Math.hypot(goal[0] - end[0], goal[1] - end[1]));
      });
    });
    if (!Number.isFinite(rMax)) rMax = farthest;
    if (!(rMax > rMin)) return null;
    return { range_min_m: rMin, range_max_m: rMax, half_aperture_deg: half, estimated: true };
  }

  /** The sonar's sector at `at` looking along `courseDeg` (compass), as a ring of local [x, y]. */
  function sectorRing(at, courseDeg, sonar) {
    const c = (90 - courseDeg) * RAD;
    const h = Math.max(sonar.half_aperture_deg, 0.5) * RAD;
    const n = 24;
    const ring = [];
    for (let i = 0; i <= n; ++i) {
      const a = c - h + 2 * h * i / n;
      ring.push([at[0] + sonar.range_max_m * Math.cos(a), at[1] + sonar.range_max_m * Math.sin(a)]);
    }
    for (let i = n; i >= 0; --i) {
      const a = c - h + 2 * h * i / n;
      ring.push([at[0] + sonar.range_min_m * Math.cos(a), at[1] + sonar.range_min_m * Math.sin(a)]);
    }
    return ring;
  }

  function format(t) {
    return t.toFixed(1) + ' s';
  }

  /** The replay box: a dive picker, play/pause, a speed-up and the time slider. */
  const ReplayControl = L.Control.extend({
    options: { position: 'bottomleft' },

    initialize: function (replay, options) {
      L.setOptions(this, options);
      this._replay = replay;
    },

    onAdd: function () {
      const r = this._replay;
      const box = L.DomUtil.create('div', 'rv-replay leaflet-bar');
      L.DomEvent.disableClickPropagation(box);
      L.DomEvent.disableScrollPropagation(box);
      const top = L.DomUtil.create('div', 'rv-replay-row', box);
      L.DomUtil.create('span', 'rv-replay-title', top).textContent = 'dive replay';
      this.select = L.DomUtil.create('select', 'rv-replay-dive', top);
      r.dives.forEach(function (d) {
        const o = L.DomUtil.create('option', '', this.select);
        o.value = String(d.dive);
        o.textContent = 'dive ' + d.dive + (d.failed ? ' (failed: ' + (d.failure || 'failure') + ')' : ' (ok)');
      }, this);
      this.play = L.DomUtil.create('button', 'rv-replay-play', top);
      this.play.type = 'button';
      this.play.textContent = '\u25b6';
      this.play.title = 'play / pause';
      this.rate = L.DomUtil.create('select', 'rv-replay-rate', top);
      [1, 5, 20, 100].forEach(function (x) {
        const o = L.DomUtil.create('option', '', this.rate);
        o.value = String(x);
        o.textContent = '\u00d7' + x;
        if (x === 5) o.selected = true;
      }, this);
      this.slider = L.DomUtil.create('input', 'rv-replay-time', box);
      this.slider.type = 'range';
      this.slider.min = '0';
      this.slider.step = '0.1';
      this.label = L.DomUtil.create('div', 'rv-replay-label', box);
      this.note = L.DomUtil.create('div', 'rv-replay-note', box);
      L.DomEvent.on(this.select, 'change', function () { r.setDive(Number(this.select.value)); }, this);
      L.DomEvent.on(this.slider, 'input', function () { r.setTime(Number(this.slider.value)); }, this);
      L.DomEvent.on(this.play, 'click', function () { r.toggle(); }, this);
      return box;
    },
  });

  /**
   * The replay on `map` (the tracks and relocations of `byLayer`), drawn through `frame`.
   * Returns null when there is no dive; else the replay, whose state() the tests read.
   */
  function makeReplay(map, byLayer, frame, knownSonar) {
    const dives = timelines(byLayer.track, byLayer.relocation);
    if (!dives.length) return null;
    const sonar = sonarOf(knownSonar, byLayer, dives);
    map.createPane('rv-pane-replay').style.zIndex = '590';  // over every layer, under the markers
    const pane = 'rv-pane-replay';
    const E = R.style.EXTRA;
    const group = L.layerGroup().addTo(map);
    const path = L.polyline([], Object.assign({ pane: pane, className: 'rv-replayed', interactive: false }, E.replayed)).addTo(group);
    const sector = L.polygon([], Object.assign({ pane: pane, className: 'rv-sonar', interactive: false }, E.sonar)).addTo(group);
    const detections = L.layerGroup().addTo(group);
    const vehicle = L.circleMarker([0, 0], Object.assign({ pane: pane, className: 'rv-vehicle', radius: 6, interactive: false }, E.vehicle)).addTo(group);
    let dive = dives[0];
    let time = 0;
    let control = null;
    let playing = null;  // the animation frame's id while playing
    let now = null;

    function detectionsBefore(t) {
      return dive.segments.filter(function (s) { return s.kind === 'leg' && s.t1 <= t; }).map(function (s) {
        return { leg: s.leg, landmark: s.to, label: s.label, failure: s.failure, time_s: s.t1, at: s.coords[s.coords.length - 1].slice() };
      });
    }

    function draw() {
      now = stateAt(dive, time);
      vehicle.setLatLng(frame.toLatLng(now.at));
      const onLeg = now.phase === 'leg' && sonar;
      sector.setLatLngs(onLeg ? sectorRing(now.at, now.course_deg, sonar).map(frame.toLatLng) : []);
      detections.clearLayers();
      detectionsBefore(time).forEach(function (d) {
        L.circleMarker(frame.toLatLng(d.at), Object.assign({ pane: pane, className: 'rv-detection rv-detection-' + d.label,
          radius: 5 }, E.detection, d.label === 'ok' ? {} : { color: '#d62728' }))
          .bindTooltip(d.label === 'ok' ? 'leg ' + d.leg + ': detected ' + R.layers.escapeHtml(d.landmark) + ' at ' + format(d.time_s)
            : 'leg ' + d.leg + ' failed at ' + format(d.time_s) + ': ' + R.layers.escapeHtml(d.failure || ''))
          .addTo(detections);
      });
      if (control) {
        control.slider.value = String(time);
        const s = now.segment;
        control.label.textContent = format(time) + ' of ' + format(dive.duration) + ': ' +
          (now.phase === 'end' ? (dive.failed ? 'failed on leg ' + s.leg : 'at the target') :
            now.phase === 'leg' ? 'leg ' + s.leg + ' ' + s.from + ' \u2192 ' + s.to + ', course ' + now.course_deg.toFixed(1) + '\u00b0'
              : 'relocating on ' + s.to);
      }
    }

    function setDive(n) {
      const d = dives.find(function (x) { return x.dive === n; });
      if (!d) throw new Error('no dive ' + n + ' in the layers (dives ' + dives.map(function (x) { return x.dive; }).join(', ') + ')');
      dive = d;
      time = 0;
      path.setLatLngs(d.segments.map(function (s) { return s.coords.map(frame.toLatLng); }));
      if (control) {
        control.select.value = String(n);
        control.slider.max = String(d.duration);
      }
      draw();
    }

    function setTime(t) {
      time = Math.max(0, Math.min(dive.duration, t));
      draw();
    }

    function toggle() {
      if (playing !== null) {
        cancelAnimationFrame(playing);
        playing = null;
        control.play.textContent = '\u25b6';
        return;
      }
      if (time >= dive.duration) setTime(0);
      let last = null;
      control.play.textContent = '\u275a\u275a';
      const step = function (ms) {
        if (last !== null) setTime(time + (ms - last) / 1000 * Number(control.rate.value));
        last = ms;
        if (time >= dive.duration) { playing = 0; toggle(); return; }
        playing = requestAnimationFrame(step);
      };
      playing = requestAnimationFrame(step);
    }

    const replay = {
      dives: dives,
      sonar: sonar,
      setDive: setDive,
      setTime: setTime,
      toggle: toggle,
      /** Stops playing (before the map is replaced). */
      stop: function () { if (playing !== null) cancelAnimationFrame(playing); playing = null; },
      /** What is shown now, in local metres and seconds (plain data, for tests and the console). */
      state: function () {
        const s = now.segment;
        return {
          dive: dive.dive, time_s: time, duration_s: dive.duration, speed_mps: dive.speed,
          position: now.at.slice(), course_deg: now.course_deg, phase: now.phase, leg: s.leg, from: s.from, to: s.to,
          detections: detectionsBefore(time), sonar: sonar, sector_drawn: sector.getLatLngs()[0].length > 0,
        };
      },
    };
    control = new ReplayControl(replay).addTo(map);
    control.note.textContent = 'relocations replayed at the dive\'s speed' + (sonar && sonar.estimated
      ? '; sonar sector estimated from the A2D rings and the detections (the layers carry no sensor)' : '');
    setDive(dive.dive);
    return replay;
  }

  R.replay = { makeReplay: makeReplay, timelines: timelines };
})(window);
