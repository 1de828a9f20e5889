// goma study: the participant's page (/p/TOKEN). Plain JS, no build step, no external resources.
// The server keeps all state; this page only renders what GET /api/p/TOKEN and the trial's
// state say, so a reload resumes where the participant was.
(function () {
  "use strict";

  // ---- constants ----------------------------------------------------------------------------

  var ITEMS = [
    { key: "helpful", text: "The assistant is helpful" },
    { key: "understands", text: "The assistant understands my goal" },
    { key: "useful", text: "The assistant's communication is useful" },
    { key: "too_much", text: "The assistant communicates more than necessary" }
  ];
  var SCALE = 7;
  var KEYS = {
    ArrowUp: "up", ArrowDown: "down", ArrowLeft: "left", ArrowRight: "right",
    w: "up", s: "down", a: "left", d: "right",
    W: "up", S: "down", A: "left", D: "right",
    " ": "stay", Spacebar: "stay"
  };
  var MAX_QUEUED_MOVES = 4;

  // ---- page state ---------------------------------------------------------------------------

  var token = tokenFromPath();
  var info = null; // GET /api/p/TOKEN
  var state = null; // the current trial's state
  var busy = false; // a step request is in flight
  var moveQueue = []; // Overcooked keys pressed while a step was in flight
  var retryFn = null;

  function $(id) { return document.getElementById(id); }

  function tokenFromPath() {
    var m = window.location.pathname.match(/\/p\/([^\/?#]+)/);
    return m ? decodeURIComponent(m[1]) : "";
  }

  function api(path) { return "/api/p/" + encodeURIComponent(token) + path; }

  // ---- HTTP ---------------------------------------------------------------------------------

  // fetch JSON; resolves to {status, body} for any HTTP answer, rejects only on network failure.
  function request(method, path, body) {
    var opts = { method: method, headers: { "Accept": "application/json" }, credentials: "same-origin" };
    if (method !== "GET") {
      opts.headers["Content-Type"] = "application/json";
      opts.headers["X-Goma-Csrf"] = info && info.csrf ? info.csrf : "";
      opts.body = JSON.stringify(body === undefined ? {} : body);
    }
    return fetch(path, opts).then(function (res) {
      return res.text().then(function (text) {
        var parsed = null;
        if (text) {
          try { parsed = JSON.parse(text); } catch (e) { parsed = { error: text }; }
        }
        return { status: res.status, body: parsed };
      });
    });
  }

  function errorText(res) {
    if (res && res.body && typeof res.body.error === "string") return res.body.error;
    return "the server answered " + (res ? res.status : "nothing");
  }

  // ---- error banner -------------------------------------------------------------------------

  function showError(message, retry) {
    retryFn = retry || null;
    $("error-text").textContent = message;
    $("error-retry").hidden = !retry;
    $("error-banner").hidden = false;
  }

  function hideError() {
    retryFn = null;
    $("error-banner").hidden = true;
  }

  $("error-retry").addEventListener("click", function () {
    var f = retryFn;
    hideError();
    if (f) f();
  });
  $("error-dismiss").addEventListener("click", hideError);

  // A request failed without an answer (network, server down) or with a 5xx: show it, keep
  // what the participant did, and offer to send it again.
  function failed(what, retry) {
    return function (err) {
      var msg = err && err.status ? errorText(err) : (err && err.message ? err.message : String(err));
      showError("Could not " + what + ": " + msg + ".", retry);
    };
  }

  // ---- screens ------------------------------------------------------------------------------

  function show(screen) {
    ["screen-loading", "screen-unknown", "screen-consent", "screen-trial", "screen-thanks"].forEach(function (id) {
      $(id).hidden = id !== screen;
    });
  }

  function load() {
    if (!token) { show("screen-unknown"); return; }
    request("GET", api("")).then(function (res) {
      if (res.status === 404) { show("screen-unknown"); return; }
      if (res.status !== 200) { throw res; }
      info = res.body;
      hideError();
      route();
    }).catch(failed("load the study", load));
  }

  function route() {
    var trials = info.trials || [];
    var done = trials.filter(function (t) { return t.done && t.rated; }).length;
    $("topbar-sub").textContent = trials.length ? done + " of " + trials.length + " tasks finished" : "";
    if (!info.consented) { show("screen-consent"); return; }
    if (info.finished) { state = null; show("screen-thanks"); return; }
    var id = info.current;
    if (id === null || id === undefined) {
      // Not finished, no current trial: the first one that still needs something.
      var next = trials.filter(function (t) { return !(t.done && t.rated); })[0];
      if (!next) { show("screen-thanks"); return; }
      id = next.id;
    }
    loadTrial(id);
  }

  $("consent-agree").addEventListener("click", function consent() {
    var btn = $("consent-agree");
    btn.disabled = true;
    request("POST", api("/consent"), {}).then(function (res) {
      btn.disabled = false;
      if (res.status >= 200 && res.status < 300) { load(); return; }
      if (res.status >= 500) throw res;
      showError("Could not record your consent: " + errorText(res) + ".", consent);
    }).catch(function (err) {
      btn.disabled = false;
      failed("record your consent", consent)(err);
    });
  });

  // ---- trial --------------------------------------------------------------------------------

  function loadTrial(id) {
    request("GET", api("/trial/" + encodeURIComponent(id))).then(function (res) {
      if (res.status !== 200) throw res;
      hideError();
      setState(res.body, true);
    }).catch(failed("load the task", function () { loadTrial(id); }));
  }

  function trialIndex(id) {
    var trials = (info && info.trials) || [];
    for (var i = 0; i < trials.length; i++) if (trials[i].id === id) return i;
    return -1;
  }

  function assistantName(label) {
    if (!label) return "Assistant";
    return /^assistant\b/i.test(label) ? label : "Assistant " + label;
  }

  function setState(s, fresh) {
    var changedTrial = !state || state.id !== s.id;
    state = s;
    if (changedTrial) moveQueue = [];
    show("screen-trial");
    render(changedTrial || fresh);
  }

  function render(newTrial) {
    var s = state;
    var trials = (info && info.trials) || [];
    var k = trialIndex(s.id);
    var title = (k >= 0 ? "Trial " + (k + 1) + " of " + trials.length : "Trial") + " — " + assistantName(s.label);
    $("trial-title").textContent = title;
    document.title = title;
    $("step-counter").textContent = s.t + " / " + s.steps_limit;
    $("step-counter").setAttribute("data-t", String(s.t));
    renderGoal(s);

    var view = s.view || {};
    var household = s.domain === "household";
    $("household-view").hidden = !household;
    $("overcooked-view").hidden = household;
    if (household) renderHousehold(view, s.done); else renderOvercooked(view, s.done);
    $("world-notice").textContent = view.last_error ? "Last move did nothing: " + view.last_error : "";
    $("world-notice").classList.toggle("error-text", !!view.last_error);

    $("chat").hidden = !s.has_chat;
    $("columns").classList.toggle("no-chat", !s.has_chat);
    if (s.has_chat) renderChat(s, newTrial);

    renderDone(s, newTrial);
    setBusy(busy);
  }

  function renderGoal(s) {
    var el = $("goal");
    el.textContent = "";
    var strong = document.createElement("strong");
    strong.textContent = "Your goal: ";
    el.appendChild(strong);
    var goal = s.goal;
    el.setAttribute("data-goal", typeof goal === "string" ? goal : JSON.stringify(goal));
    if (Array.isArray(goal)) {
      if (goal.length === 1) {
        el.appendChild(document.createTextNode(goalText(goal[0], s)));
      } else {
        var ul = document.createElement("ul");
        goal.forEach(function (g) {
          var li = document.createElement("li");
          li.textContent = goalText(g, s);
          ul.appendChild(li);
        });
        el.appendChild(ul);
      }
    } else {
      var text = goalText(goal, s);
      var m = /^(Put|Deliver)\s+(.*?)\.?$/.exec(text);
      var parts = m ? m[2].split(/\s+and\s+(?=\d)/) : [text];
      if (m && parts.length > 1) {
        el.appendChild(document.createTextNode(m[1] + ":"));
        var list = document.createElement("ul");
        parts.forEach(function (part) {
          var li = document.createElement("li");
          li.textContent = part;
          list.appendChild(li);
        });
        el.appendChild(list);
      } else {
        el.appendChild(document.createTextNode(text));
      }
    }
  }

  // A goal item as words: plain text as given; a household predicate `on_plate_40:2` as
  // "put 2 plate on coffeetable(40)" when the view names the place.
  function goalText(g, s) {
    if (g === null || g === undefined) return "";
    if (typeof g === "object") return g.text || g.name || JSON.stringify(g);
    var m = /^(on|inside)_(.+)_(\d+):(\d+)$/.exec(String(g));
    if (!m) return String(g);
    var place = placeName(m[3], s) || "#" + m[3];
    return "put " + m[4] + " " + m[2] + " " + m[1] + " " + place;
  }

  function placeName(id, s) {
    var v = (s && s.view) || {};
    var names = [];
    (v.seen || []).forEach(function (o) { names.push(o.name, o.where); });
    (v.rooms || []).forEach(function (r) { names.push(r); });
    var suffix = "(" + id + ")";
    for (var i = 0; i < names.length; i++) {
      if (typeof names[i] === "string" && names[i].slice(-suffix.length) === suffix) return names[i];
    }
    return null;
  }

  // ---- household ----------------------------------------------------------------------------

  function sameRoom(a, b) {
    if (!a || !b) return false;
    if (a === b) return true;
    var strip = function (x) { return String(x).replace(/\s*\(\d+\)\s*$/, "").toLowerCase(); };
    return strip(a) === strip(b) && (String(a).indexOf("(") < 0 || String(b).indexOf("(") < 0);
  }

  function renderHousehold(v, over) {
    $("hh-room").textContent = v.room || "—";
    $("hh-room").setAttribute("data-room", v.room || "");
    var holding = v.holding || [];
    $("hh-holding").textContent = holding.length ? holding.join(", ") : "nothing";
    $("hh-holding").setAttribute("data-holding", JSON.stringify(holding));

    var rooms = $("hh-rooms");
    rooms.textContent = "";
    (v.rooms || []).forEach(function (r) {
      var li = document.createElement("li");
      li.textContent = r;
      li.setAttribute("data-room", r);
      if (sameRoom(r, v.room)) { li.className = "current"; li.setAttribute("aria-current", "location"); }
      rooms.appendChild(li);
    });

    // Walking to something you see is done from the list of what you see.
    var walkTo = {};
    (v.actions || []).forEach(function (a) {
      if (a.kind === "walk") walkTo[String(a.text).replace(/^walk to\s+/, "")] = a;
    });

    var seen = $("hh-seen");
    seen.textContent = "";
    var items = (v.seen || []).slice().sort(function (a, b) {
      var r = function (o) { return o.object ? 0 : (o.open === true || o.open === false) ? 1 : 2; };
      return r(a) - r(b);
    });
    if (!items.length) {
      var none = document.createElement("li");
      none.className = "empty";
      none.textContent = "nothing here";
      seen.appendChild(none);
    }
    items.forEach(function (o) {
      var li = document.createElement("li");
      li.setAttribute("data-name", o.name);
      li.setAttribute("data-where", o.where || "");
      if (o.open === true || o.open === false) li.setAttribute("data-open", String(o.open));
      if (o.object !== undefined) li.setAttribute("data-object", String(!!o.object));
      if (o.object) li.className = "object";
      var go = over ? null : walkTo[o.name];
      var name = document.createElement(go ? "button" : "span");
      name.className = "name";
      name.textContent = o.name;
      if (go) {
        name.type = "button";
        name.className = "name go act";
        name.title = go.text;
        name.setAttribute("aria-label", go.text);
        name.setAttribute("data-action", String(go.action));
        name.setAttribute("data-kind", "walk");
        name.setAttribute("data-text", go.text);
        name.addEventListener("click", function () { step(String(go.action)); });
      }
      li.appendChild(name);
      if (o.where && !sameRoom(String(o.where).replace(/^inside\s+/, ""), v.room)) {
        var where = document.createElement("span");
        where.className = "where";
        where.textContent = " " + o.where;
        li.appendChild(where);
      }
      if (o.open === true || o.open === false) {
        var st = document.createElement("span");
        st.className = "state";
        st.textContent = o.open ? " (open)" : " (closed)";
        li.appendChild(st);
      }
      seen.appendChild(li);
    });

    var box = $("hh-actions");
    box.textContent = "";
    var actions = over ? [] : (v.actions || []);
    if (!actions.length) {
      var p = document.createElement("p");
      p.className = "empty";
      p.textContent = over ? "The task is over." : "No action is possible now.";
      box.appendChild(p);
      return;
    }
    // Walks are many (every place of the apartment): rooms and what you see first, the rest
    // folded away with a filter.
    var rooms = v.rooms || [];
    var goalWords = state && typeof state.goal === "string" ? state.goal : JSON.stringify((state && state.goal) || "");
    var seenNames = (v.seen || []).map(function (o) { return o.name; });
    var walkTarget = function (a) { return String(a.text).replace(/^walk to\s+/, ""); };
    var groups = {};
    var order = [];
    var put = function (key, a) {
      if (order.indexOf(key) < 0) order.push(key);
      (groups[key] = groups[key] || []).push(a);
    };
    actions.forEach(function (a) {
      var kind = a.kind || "other";
      if (kind === "walk") {
        var to = walkTarget(a);
        if (seenNames.indexOf(to) >= 0) return; // a button in the list of what you see
        // Rooms and the places the goal names (e.g. the table to set) stay at hand.
        var named = goalWords.indexOf(to) >= 0;
        put(rooms.indexOf(to) >= 0 || named ? "walk" : "walk elsewhere", a);
      } else {
        put(kind, a);
      }
    });
    var rank = function (key) {
      var fixed = ["walk", "walk here", "open", "close", "grab", "put", "switch", "wait", "walk elsewhere"];
      var i = fixed.indexOf(key);
      return i < 0 ? fixed.length - 1.5 : i;
    };
    order.sort(function (a, b) { return rank(a) - rank(b); });
    order.forEach(function (key) {
      var list = groups[key];
      var row = document.createElement("div");
      row.className = "action-group";
      var kind = key.split(" ")[0];
      row.setAttribute("data-kind", kind);
      row.setAttribute("data-group", key);
      row.setAttribute("role", "group");
      row.setAttribute("aria-label", key === "walk" ? "walk to a room" : key);
      var label = document.createElement("span");
      label.className = "kind";
      label.textContent = key === "walk here" ? "go to" : key === "walk elsewhere" ? "" : kind;
      var buttons = list.map(function (a) {
        var b = document.createElement("button");
        b.type = "button";
        b.textContent = key === "walk here" ? walkTarget(a) : a.text;
        b.title = a.text;
        b.setAttribute("data-action", String(a.action));
        b.setAttribute("data-kind", kind);
        b.setAttribute("data-text", a.text);
        b.className = "act";
        b.addEventListener("click", function () { step(String(a.action)); });
        return b;
      });
      if (key !== "walk elsewhere") {
        row.appendChild(label);
        buttons.forEach(function (b) { row.appendChild(b); });
        box.appendChild(row);
        return;
      }
      var details = document.createElement("details");
      details.id = "walk-elsewhere";
      details.open = elsewhereOpen;
      details.addEventListener("toggle", function () { elsewhereOpen = details.open; });
      var summary = document.createElement("summary");
      summary.textContent = "Walk to another place (" + list.length + ")";
      details.appendChild(summary);
      var filterLabel = document.createElement("label");
      filterLabel.className = "filter";
      filterLabel.setAttribute("for", "walk-filter");
      filterLabel.textContent = "Filter ";
      var filter = document.createElement("input");
      filter.type = "text";
      filter.id = "walk-filter";
      filter.autocomplete = "off";
      filter.placeholder = "e.g. fridge";
      filter.value = elsewhereFilter;
      var apply = function () {
        elsewhereFilter = filter.value;
        var f = filter.value.trim().toLowerCase();
        buttons.forEach(function (b) { b.hidden = !!f && b.textContent.toLowerCase().indexOf(f) < 0; });
      };
      filter.addEventListener("input", apply);
      filterLabel.appendChild(filter);
      details.appendChild(filterLabel);
      buttons.forEach(function (b) { row.appendChild(b); });
      details.appendChild(row);
      box.appendChild(details);
      apply();
    });
  }

  var elsewhereOpen = false;
  var elsewhereFilter = "";

  // ---- Overcooked ---------------------------------------------------------------------------

  var CELL_CLASS = {
    "?": "c-hidden", "-": "c-counter", "/": "c-board", "*": "c-window", "S": "c-stove",
    "D": "c-door", "p": "c-plate", " ": "c-floor"
  };

  function cellClass(ch, meaning) {
    if (CELL_CLASS[ch]) return CELL_CLASS[ch];
    var m = String(meaning || "").toLowerCase();
    if (/\byou\b|human|participant/.test(m)) return "c-you";
    if (/assistant|partner|robot/.test(m)) return "c-assistant";
    if (/hidden|unknown|not seen|other room/.test(m)) return "c-hidden";
    if (/counter|wall/.test(m)) return "c-counter";
    if (/stove/.test(m)) return "c-stove";
    if (/board/.test(m)) return "c-board";
    if (/deliver|window/.test(m)) return "c-window";
    if (/door/.test(m)) return "c-door";
    if (/plate/.test(m)) return "c-plate";
    if (/floor/.test(m)) return "c-floor";
    return "c-item";
  }

  function legendOf(v) {
    var legend = v.legend || {};
    if (Array.isArray(legend)) {
      var out = {};
      legend.forEach(function (e) { if (e && e.char !== undefined) out[e.char] = e.meaning || e.text || ""; });
      return out;
    }
    return legend;
  }

  // The legend's characters: you and the assistant first, the hidden room last.
  function legendOrder(legend) {
    var rank = function (ch) {
      var c = cellClass(ch, legend[ch]);
      return c === "c-you" ? 0 : c === "c-assistant" ? 1 : c === "c-hidden" ? 3 : 2;
    };
    return Object.keys(legend).sort(function (a, b) { return rank(a) - rank(b) || (a < b ? -1 : a > b ? 1 : 0); });
  }

  function listText(x) {
    if (x === null || x === undefined) return "—";
    if (Array.isArray(x)) return x.length ? x.map(listText).join(", ") : "nothing";
    if (typeof x === "object") return JSON.stringify(x);
    return String(x);
  }

  function renderOvercooked(v, over) {
    var rows = v.rows || [];
    var legend = legendOf(v);
    var width = rows.reduce(function (w, r) { return Math.max(w, Array.from(r).length); }, 0);
    var grid = $("oc-grid");
    grid.textContent = "";
    grid.style.gridTemplateColumns = "repeat(" + width + ", 2.4rem)";
    grid.setAttribute("data-rows", JSON.stringify(rows));
    rows.forEach(function (row, y) {
      var chars = Array.from(row);
      while (chars.length < width) chars.push(" ");
      chars.forEach(function (ch, x) {
        var c = document.createElement("div");
        c.className = "cell " + cellClass(ch, legend[ch]);
        c.textContent = ch === " " ? "" : ch;
        c.setAttribute("data-x", String(x));
        c.setAttribute("data-y", String(y));
        c.setAttribute("data-char", ch);
        if (legend[ch]) c.title = legend[ch];
        grid.appendChild(c);
      });
    });
    grid.setAttribute("aria-label", "the kitchen, " + rows.length + " rows");

    var ul = $("oc-legend");
    ul.textContent = "";
    legendOrder(legend).forEach(function (ch) {
      var li = document.createElement("li");
      li.setAttribute("data-char", ch);
      li.setAttribute("data-meaning", legend[ch]);
      var sw = document.createElement("span");
      sw.className = "cell " + cellClass(ch, legend[ch]);
      sw.textContent = ch === " " ? "" : ch;
      li.appendChild(sw);
      var t = document.createElement("span");
      t.textContent = (ch === " " ? "(blank) " : "") + legend[ch];
      li.appendChild(t);
      ul.appendChild(li);
    });

    $("oc-recipe").textContent = listText(v.recipe);
    var held = v.holding === null || v.holding === undefined || v.holding === "" ? "" : listText(v.holding);
    $("oc-holding").setAttribute("data-holding", held);
    // `tomato_chopped and plate` reads "chopped tomato and plate".
    $("oc-holding").textContent = held ? held.replace(/\b([a-z]+)_(fresh|chopped|cooking|cooked)\b/gi, "$2 $1") : "nothing";
    var recipes = Array.isArray(v.recipe) ? v.recipe.length : null;
    $("oc-delivered").textContent = typeof v.delivered === "number" && recipes !== null
      ? v.delivered + " of " + recipes : listText(v.delivered);

    var allowed = v.actions || ["up", "down", "left", "right", "stay"];
    Array.prototype.forEach.call($("oc-moves").querySelectorAll("button"), function (b) {
      var a = b.getAttribute("data-action");
      b.setAttribute("data-allowed", !over && allowed.indexOf(a) >= 0 ? "true" : "false");
    });
  }

  Array.prototype.forEach.call(document.querySelectorAll("#oc-moves button"), function (b) {
    b.addEventListener("click", function () { move(b.getAttribute("data-action")); });
  });

  function typingTarget(el) {
    if (!el) return false;
    var tag = el.tagName;
    return tag === "INPUT" || tag === "TEXTAREA" || tag === "SELECT" || el.isContentEditable;
  }

  document.addEventListener("keydown", function (e) {
    if (!state || state.domain === "household" || state.done) return;
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    if (typingTarget(e.target)) return;
    if (e.target && e.target.closest && e.target.closest("#error-banner, #chat")) return;
    var a = KEYS[e.key];
    if (!a) return;
    e.preventDefault();
    move(a);
  });

  // An Overcooked move: sent now, or queued (a few) while the previous one is in flight, so
  // fast key presses are not lost.
  function move(a) {
    if (!state || state.done) return;
    if (busy) {
      if (moveQueue.length < MAX_QUEUED_MOVES) moveQueue.push(a);
      return;
    }
    step(a);
  }

  // ---- steps --------------------------------------------------------------------------------

  function setBusy(b) {
    busy = b;
    var over = !state || state.done;
    Array.prototype.forEach.call(document.querySelectorAll("#hh-actions button, #oc-moves button"), function (btn) {
      btn.disabled = b || over || btn.getAttribute("data-allowed") === "false";
    });
    document.body.setAttribute("data-busy", b ? "true" : "false");
  }

  function step(action) {
    if (!state || state.done || busy) return;
    var id = state.id;
    var t = state.t;
    setBusy(true);
    var send = function () {
      setBusy(true);
      request("POST", api("/trial/" + encodeURIComponent(id) + "/step"), { t: t, action: action }).then(function (res) {
        setBusy(false);
        if (res.status === 200) {
          hideError();
          elsewhereOpen = false;
          elsewhereFilter = "";
          setState(res.body, false);
          nextQueued();
          return;
        }
        moveQueue = [];
        if (res.status === 409) {
          // Another tab or a double click made this step already, or the trial is over.
          if (res.body && res.body.state) { hideError(); setState(res.body.state, false); }
          else loadTrial(id);
          return;
        }
        if (res.status === 422) {
          showError("That action is not possible now: " + errorText(res) + ".", null);
          loadTrial(id);
          return;
        }
        if (res.status >= 500) throw res;
        showError("Your move was refused: " + errorText(res) + ".", send);
      }).catch(function (err) {
        setBusy(false);
        moveQueue = [];
        // Keep the move: Retry sends the same step again (a 409 then tells whether it was made).
        failed("send your move", send)(err);
      });
    };
    send();
  }

  function nextQueued() {
    if (!moveQueue.length || !state || state.done) { moveQueue = []; return; }
    step(moveQueue.shift());
  }

  // ---- chat ---------------------------------------------------------------------------------

  function renderChat(s, newTrial) {
    var log = $("chat-log");
    var atBottom = log.scrollHeight - log.scrollTop - log.clientHeight < 40;
    log.textContent = "";
    var chat = s.chat || [];
    chat.forEach(function (m, i) {
      var from = m.from === "you" ? "you" : "assistant";
      var li = document.createElement("li");
      li.className = "from-" + from;
      li.setAttribute("data-from", from);
      li.setAttribute("data-t", String(m.t));
      li.setAttribute("data-i", String(i));
      var who = document.createElement("span");
      who.className = "who";
      who.textContent = from === "you" ? "You:" : assistantName(s.label) + ":";
      var text = document.createElement("span");
      text.className = "text";
      text.textContent = m.text;
      var when = document.createElement("span");
      when.className = "when";
      when.textContent = "step " + m.t;
      li.appendChild(who);
      li.appendChild(text);
      li.appendChild(when);
      log.appendChild(li);
    });
    (s.pending || []).forEach(function (p) {
      var li = document.createElement("li");
      li.className = "from-you pending";
      li.setAttribute("data-from", "you");
      li.setAttribute("data-pending", "true");
      var who = document.createElement("span");
      who.className = "who";
      who.textContent = "You:";
      var text = document.createElement("span");
      text.className = "text";
      text.textContent = typeof p === "string" ? p : (p && p.text) || "";
      var when = document.createElement("span");
      when.className = "when";
      when.textContent = "(heard at your next move)";
      li.appendChild(who);
      li.appendChild(text);
      li.appendChild(when);
      log.appendChild(li);
    });
    if (!chat.length && !(s.pending || []).length) {
      var empty = document.createElement("li");
      empty.className = "empty";
      empty.textContent = "No messages yet.";
      log.appendChild(empty);
    }
    if (atBottom || newTrial) log.scrollTop = log.scrollHeight;

    var over = !!s.done;
    $("chat-input").disabled = over;
    $("chat-send").disabled = over || chatBusy;
    if (newTrial) {
      $("chat-error").textContent = "";
      renderExamples(s);
    }
  }

  // Sentences the server's templates understand (the page offers them as examples).
  function renderExamples(s) {
    var ul = $("chat-examples");
    ul.textContent = "";
    var ex;
    if (s.domain === "household") {
      var m = /\d+\s+([a-z_]+)\s+(on|inside)\s/i.exec(String(Array.isArray(s.goal) ? s.goal[0] : s.goal || ""));
      var cls = m ? m[1] : "plate";
      ex = [
        "Help me with the " + plural(cls),
        "Where is the " + cls + "?",
        "The " + cls + " is in the fridge",
        "I don't know"
      ];
    } else {
      var items = [];
      var legend = legendOf((s.view || {}));
      Object.keys(legend).forEach(function (ch) {
        var f = /^fresh\s+(.+)$/.exec(String(legend[ch]));
        if (f) items.push(f[1]);
      });
      var a = items[0] || "tomato";
      var b = items[1] || a;
      ex = ["How far is your " + a + "?", "My " + b + " is ready", "My " + a + " is cooking"];
    }
    ex.forEach(function (e) {
      var li = document.createElement("li");
      var btn = document.createElement("button");
      btn.type = "button";
      btn.className = "example";
      btn.textContent = e;
      btn.title = "put this sentence in the message box";
      btn.addEventListener("click", function () {
        var input = $("chat-input");
        input.value = e;
        input.focus();
      });
      li.appendChild(btn);
      ul.appendChild(li);
    });
  }

  function plural(word) {
    return /(s|x|ch|sh)$/.test(word) ? word + "es" : word + "s";
  }

  var chatBusy = false;

  $("chat-form").addEventListener("submit", function (e) {
    e.preventDefault();
    sendChat();
  });

  function sendChat() {
    if (!state || state.done || chatBusy) return;
    var input = $("chat-input");
    var text = input.value.trim();
    if (!text) return;
    var id = state.id;
    chatBusy = true;
    $("chat-send").disabled = true;
    $("chat-error").textContent = "";
    request("POST", api("/trial/" + encodeURIComponent(id) + "/chat"), { text: text }).then(function (res) {
      chatBusy = false;
      $("chat-send").disabled = false;
      if (res.status === 200) {
        // Clear only what was sent (the participant may have typed on meanwhile).
        if (input.value.trim() === text) input.value = "";
        hideError();
        if (res.body && res.body.state) setState(res.body.state, false);
        return;
      }
      if (res.status === 422 || res.status === 413 || res.status === 409) {
        // Not understood / too long / over: say so next to the box, keep the typed text.
        var msg = errorText(res);
        if (res.status === 413) msg = "That message is too long (500 bytes at most).";
        $("chat-error").textContent = msg;
        if (res.status === 409 && res.body && res.body.state) setState(res.body.state, false);
        return;
      }
      if (res.status >= 500) throw res;
      $("chat-error").textContent = errorText(res);
    }).catch(function (err) {
      chatBusy = false;
      $("chat-send").disabled = false;
      failed("send your message", sendChat)(err);
    });
  }

  // ---- result and ratings -------------------------------------------------------------------

  function buildScales() {
    var box = $("ratings-scales");
    box.textContent = "";
    ITEMS.forEach(function (item) {
      var fs = document.createElement("fieldset");
      fs.className = "rating";
      fs.id = "rate-" + item.key;
      var lg = document.createElement("legend");
      lg.textContent = item.text;
      fs.appendChild(lg);
      var scale = document.createElement("div");
      scale.className = "scale";
      var left = document.createElement("span");
      left.className = "end";
      left.textContent = "Strongly disagree";
      left.setAttribute("aria-hidden", "true");
      scale.appendChild(left);
      for (var v = 1; v <= SCALE; v++) {
        var label = document.createElement("label");
        var input = document.createElement("input");
        input.type = "radio";
        input.name = item.key;
        input.value = String(v);
        input.id = "rate-" + item.key + "-" + v;
        input.setAttribute("data-item", item.key);
        var aria = v + (v === 1 ? " (Strongly disagree)" : v === SCALE ? " (Strongly agree)" : v === 4 ? " (Neutral)" : "");
        input.setAttribute("aria-label", item.text + ": " + aria);
        input.addEventListener("change", updateSubmit);
        label.setAttribute("for", input.id);
        label.appendChild(input);
        label.appendChild(document.createTextNode(String(v)));
        scale.appendChild(label);
      }
      var right = document.createElement("span");
      right.className = "end right";
      right.textContent = "Strongly agree";
      right.setAttribute("aria-hidden", "true");
      scale.appendChild(right);
      fs.appendChild(scale);
      box.appendChild(fs);
    });
  }

  function ratingValues() {
    var out = {};
    var all = true;
    ITEMS.forEach(function (item) {
      var checked = document.querySelector('input[name="' + item.key + '"]:checked');
      if (checked) out[item.key] = parseInt(checked.value, 10); else all = false;
    });
    return all ? out : null;
  }

  var ratingBusy = false;

  function updateSubmit() {
    $("submit-ratings").disabled = ratingBusy || ratingValues() === null;
  }

  function renderDone(s, newTrial) {
    var done = $("trial-done");
    if (!s.done) { done.hidden = true; return; }
    var wasHidden = done.hidden;
    done.hidden = false;
    done.setAttribute("data-success", s.success ? "true" : "false");
    var line = $("result-line");
    if (s.success) {
      line.textContent = "Goal reached in " + s.t + " steps. Well done!";
      line.className = "result success";
    } else {
      line.textContent = "Time is up: the goal was not reached within " + s.steps_limit + " steps.";
      line.className = "result failure";
    }
    $("ratings-form").hidden = !!s.rated;
    $("rated-note").hidden = !s.rated;
    if (newTrial || wasHidden) {
      buildScales();
      updateSubmit();
      done.scrollIntoView({ block: "nearest" });
    }
  }

  $("ratings-form").addEventListener("submit", function (e) {
    e.preventDefault();
    submitRatings();
  });

  function submitRatings() {
    var values = ratingValues();
    if (!values || !state || ratingBusy) return;
    var id = state.id;
    ratingBusy = true;
    updateSubmit();
    request("POST", api("/trial/" + encodeURIComponent(id) + "/rating"), values).then(function (res) {
      ratingBusy = false;
      updateSubmit();
      if (res.status >= 200 && res.status < 300) { hideError(); load(); return; }
      if (res.status === 409) { load(); return; } // already rated (another tab): go on
      if (res.status >= 500) throw res;
      showError("Your ratings were refused: " + errorText(res) + ".", submitRatings);
    }).catch(function (err) {
      ratingBusy = false;
      updateSubmit();
      failed("save your ratings", submitRatings)(err);
    });
  }

  load();
})();
