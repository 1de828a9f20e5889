// goma study: the researcher's page (/admin). Every request carries
// `Authorization: Bearer <token>`; the token is asked for once and kept in sessionStorage.
(function () {
  "use strict";

  var KEY = "goma-study-admin-token";
  var RATING_ITEMS = [
    ["helpful", "helpful"],
    ["understands", "understands my goal"],
    ["useful", "communication useful"],
    ["too_much", "communicates too much"]
  ];
  var figUrl = null;
  var retryFn = null;

  function $(id) { return document.getElementById(id); }

  function getToken() {
    try { return window.sessionStorage.getItem(KEY) || ""; } catch (e) { return ""; }
  }
  function setToken(t) {
    try {
      if (t) window.sessionStorage.setItem(KEY, t); else window.sessionStorage.removeItem(KEY);
    } catch (e) { /* storage off: the token lives for this page only */ }
    memToken = t;
  }
  var memToken = getToken();

  // ---- HTTP ---------------------------------------------------------------------------------

  function Unauthorized() { this.message = "wrong token"; }

  function call(method, path, body, as) {
    var opts = { method: method, headers: { "Authorization": "Bearer " + memToken }, credentials: "same-origin" };
    if (method !== "GET") {
      opts.headers["Content-Type"] = "application/json";
      opts.body = JSON.stringify(body === undefined ? {} : body);
    }
    return fetch(path, opts).then(function (res) {
      if (res.status === 401) throw new Unauthorized();
      if (as === "blob") {
        if (!res.ok) return res.text().then(function (t) { throw new Error(messageOf(res.status, t)); });
        return res.blob();
      }
      return res.text().then(function (t) {
        if (!res.ok) throw new Error(messageOf(res.status, t));
        return t ? JSON.parse(t) : null;
      });
    });
  }

  function messageOf(status, text) {
    try {
      var j = JSON.parse(text);
      if (j && j.error) return j.error + " (" + status + ")";
    } catch (e) { /* not JSON */ }
    return "the server answered " + status + (text ? ": " + text.slice(0, 200) : "");
  }

  function showError(msg, retry) {
    retryFn = retry || null;
    $("error-text").textContent = msg;
    $("error-retry").hidden = !retry;
    $("error-banner").hidden = false;
  }
  function hideError() { retryFn = null; $("error-banner").hidden = true; }
  $("error-retry").addEventListener("click", function () { var f = retryFn; hideError(); if (f) f(); });
  $("error-dismiss").addEventListener("click", hideError);

  function handle(what, retry) {
    return function (err) {
      if (err instanceof Unauthorized) { askToken(true); return; }
      showError("Could not " + what + ": " + (err && err.message ? err.message : String(err)) + ".", retry);
    };
  }

  // ---- token --------------------------------------------------------------------------------

  function askToken(wrong) {
    setToken("");
    $("dashboard").hidden = true;
    $("login").hidden = false;
    $("login-error").hidden = !wrong;
    $("admin-status").textContent = wrong ? "wrong token" : "";
    $("admin-token").value = "";
    $("admin-token").focus();
  }

  $("login-form").addEventListener("submit", function (e) {
    e.preventDefault();
    var t = $("admin-token").value.trim();
    if (!t) return;
    setToken(t);
    refresh();
  });

  $("logout").addEventListener("click", function () { askToken(false); });

  // ---- dashboard ----------------------------------------------------------------------------

  function refresh() {
    if (!memToken) { askToken(false); return; }
    // Progress first: it tells whether the token is right before the rest is asked for.
    call("GET", "/api/admin/progress").then(function (p) {
      $("login").hidden = true;
      $("dashboard").hidden = false;
      $("admin-status").textContent = "updated " + new Date().toLocaleTimeString();
      hideError();
      renderProgress(p);
      loadSummary();
      loadFig();
    }).catch(handle("load the progress", refresh));
  }

  $("refresh").addEventListener("click", refresh);

  $("new-participant").addEventListener("click", function create() {
    var btn = $("new-participant");
    btn.disabled = true;
    call("POST", "/api/admin/participants", {}).then(function (r) {
      btn.disabled = false;
      var link = absolute(r.link || ("/p/" + r.token));
      var out = $("new-link");
      out.textContent = "New link: ";
      var a = document.createElement("a");
      a.href = link;
      a.textContent = link;
      a.id = "new-link-url";
      out.appendChild(a);
      refresh();
    }).catch(function (err) {
      btn.disabled = false;
      handle("create a participant", create)(err);
    });
  });

  function absolute(link) {
    try { return new URL(link, window.location.origin).href; } catch (e) { return link; }
  }

  function el(tag, text, cls) {
    var e = document.createElement(tag);
    if (text !== undefined && text !== null) e.textContent = String(text);
    if (cls) e.className = cls;
    return e;
  }

  function table(headers, rows, numeric) {
    var t = el("table");
    var thead = el("thead");
    var tr = el("tr");
    headers.forEach(function (h, i) { tr.appendChild(el("th", h, numeric && numeric[i] ? "num" : "")); });
    thead.appendChild(tr);
    t.appendChild(thead);
    var tbody = el("tbody");
    rows.forEach(function (r) {
      var row = el("tr");
      r.forEach(function (c, i) {
        var td = el("td", null, numeric && numeric[i] ? "num" : "");
        if (c instanceof Node) td.appendChild(c); else td.textContent = c === null || c === undefined ? "—" : String(c);
        row.appendChild(td);
      });
      tbody.appendChild(row);
    });
    t.appendChild(tbody);
    return t;
  }

  function num(x, digits) {
    if (x === null || x === undefined || x === "") return "—";
    if (typeof x !== "number") return String(x);
    return x.toFixed(digits === undefined ? 2 : digits);
  }

  function trialsDone(p) {
    if (typeof p.trials_done === "number") {
      var total = typeof p.trials_total === "number" ? p.trials_total
        : typeof p.trials === "number" ? p.trials : Array.isArray(p.trials) ? p.trials.length : null;
      return p.trials_done + (total === null ? "" : " / " + total);
    }
    if (Array.isArray(p.trials)) {
      var d = p.trials.filter(function (t) { return t.done || t.finished; }).length;
      return d + " / " + p.trials.length;
    }
    if (typeof p.done === "number") return String(p.done);
    return "—";
  }

  function when(x) {
    if (!x) return "no";
    if (x === true) return "yes";
    var d = new Date(x);
    return isNaN(d.getTime()) ? String(x) : d.toLocaleString();
  }

  function renderProgress(p) {
    var list = Array.isArray(p) ? p : (p && (p.participants || p.rows)) || [];
    var box = $("progress");
    box.textContent = "";
    if (p && typeof p.trials === "number" && typeof p.done === "number") {
      $("admin-status").textContent += " · " + list.length + " participants, " + p.done + " of " + p.trials + " trials done";
    }
    if (!list.length) { box.appendChild(el("p", "No participants yet.", "empty")); return; }
    var rows = list.map(function (q, i) {
      var link = q.link || (q.token ? "/p/" + q.token : "");
      var a = el("a", absolute(link), "link-cell");
      a.href = absolute(link);
      var total = typeof q.trials === "number" ? q.trials : Array.isArray(q.trials) ? q.trials.length : null;
      var done = typeof q.done === "number" ? q.done : typeof q.trials_done === "number" ? q.trials_done : null;
      return [
        q.number !== undefined ? q.number : i,
        a,
        q.consented === undefined ? "—" : when(q.consented),
        done === null ? trialsDone(q) : done + (total === null ? "" : " / " + total),
        typeof q.rated === "number" ? q.rated + (total === null ? "" : " / " + total) : "—"
      ];
    });
    var t = table(["#", "link", "consented", "trials done", "rated"], rows, [true, false, false, true, true]);
    t.id = "progress-table";
    box.appendChild(t);
  }

  function loadSummary() {
    call("GET", "/api/admin/summary").then(renderSummary).catch(handle("load the summary", loadSummary));
  }

  function humanOf(s) {
    if (!s) return null;
    if (s.domains && s.domains.human) return s.domains.human;
    if (s.human) return s.human;
    if (s.methods) return s;
    return null;
  }

  function renderSummary(s) {
    var human = humanOf(s);
    var box = $("summary");
    box.textContent = "";
    $("tests").textContent = "";
    $("ratings").textContent = "";
    if (!human || !human.methods || !Object.keys(human.methods).length) {
      box.appendChild(el("p", "No finished trials yet.", "empty"));
    } else {
      var methods = human.methods;
      var rows = Object.keys(methods).map(function (m) {
        var r = methods[m];
        var sp = num(r.speedup_mean);
        if (Array.isArray(r.speedup_ci95) && r.speedup_mean !== null && r.speedup_mean !== undefined) {
          sp += " ± " + num((r.speedup_ci95[1] - r.speedup_ci95[0]) / 2);
        }
        return [m, r.episodes, num(r.success_rate), sp, num(r.cost_mean), num(r.utterances_mean)];
      });
      box.appendChild(table(["method", "episodes", "success rate", "speedup (mean ± 95% CI)", "cost", "utterances"],
        rows, [false, true, true, true, true, true]));
    }

    var tests = (human && human.tests) || {};
    var tk = Object.keys(tests);
    if (!tk.length) $("tests").appendChild(el("p", "No paired tests (they need matched pairs).", "empty"));
    else {
      $("tests").appendChild(table(["test", "pairs", "steps p", "cost p"],
        tk.map(function (k) { var t = tests[k]; return [k, t.pairs, num(t.steps_p, 3), num(t.cost_p, 3)]; }),
        [false, true, true, true]));
    }

    var ratings = ratingsOf(human, s);
    var rk = Object.keys(ratings);
    if (!rk.length) $("ratings").appendChild(el("p", "No ratings yet.", "empty"));
    else {
      $("ratings").appendChild(table(["method", "n"].concat(RATING_ITEMS.map(function (i) { return i[1]; })),
        rk.map(function (m) {
          var r = ratings[m] || {};
          var n = r.n !== undefined ? r.n : r.count !== undefined ? r.count : r.ratings;
          return [m, n === undefined ? "—" : n].concat(RATING_ITEMS.map(function (i) {
            var v = r[i[0]] !== undefined ? r[i[0]] : r[i[0] + "_mean"];
            if (v && typeof v === "object") {
              var txt = num(v.mean);
              if (Array.isArray(v.ci95) && typeof v.ci95[0] === "number" && typeof v.ci95[1] === "number") {
                txt += " ± " + num((v.ci95[1] - v.ci95[0]) / 2);
              } else if (typeof v.sd === "number") {
                txt += " (sd " + num(v.sd) + ")";
              }
              return txt;
            }
            return num(v);
          }));
        }), [false, true, true, true, true, true]));
    }
  }

  // The ratings per method, wherever the summary keeps them: `ratings` beside the table (an
  // object by method, or a list of rows with `method`), or inside each method's row.
  function ratingsOf(human, s) {
    var r = (human && human.ratings) || (s && s.ratings) || null;
    var out = {};
    if (Array.isArray(r)) {
      r.forEach(function (row) { if (row && row.method) out[row.method] = row; });
      return out;
    }
    if (r && typeof r === "object") {
      if (r.methods && typeof r.methods === "object") return r.methods;
      return r;
    }
    var methods = (human && human.methods) || {};
    Object.keys(methods).forEach(function (m) {
      if (methods[m] && methods[m].ratings) out[m] = methods[m].ratings;
    });
    return out;
  }

  function loadFig() {
    var img = $("fig3");
    $("fig-note").textContent = "Loading…";
    call("GET", "/api/admin/fig3.svg", undefined, "blob").then(function (blob) {
      if (figUrl) URL.revokeObjectURL(figUrl);
      figUrl = URL.createObjectURL(blob.type ? blob : new Blob([blob], { type: "image/svg+xml" }));
      img.src = figUrl;
      img.hidden = false;
      $("fig-note").textContent = "";
    }).catch(function (err) {
      if (err instanceof Unauthorized) { askToken(true); return; }
      img.hidden = true;
      $("fig-note").textContent = "No plot yet: " + (err && err.message ? err.message : String(err));
    });
  }

  refresh();
})();
