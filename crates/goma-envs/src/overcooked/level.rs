//! Level files: the grid, the recipes to deliver, the agents' start positions and the optional
//! `[legend]` and `[cook_time]` sections. The format is specified in the [module
//! docs](super#the-level-format); this module parses and validates it.

use std::cmp::Ordering;
use std::fmt::{self, Write as _};
use std::fs;
use std::path::Path;

use super::object::Object;
use super::recipe::{Ingredient, Process, Recipe};
use crate::overcooked::error::LevelError;

/// Steps an item needs on a stove when the level has no `[cook_time]` section.
pub const DEFAULT_COOK_TIME: u16 = 4;
/// The largest `[cook_time]` accepted (the episode step limit).
pub const MAX_COOK_TIME: u16 = super::MAX_STEPS;
/// The largest grid side accepted, in cells.
pub const MAX_SIDE: usize = 256;
/// The most recipes one level may list.
pub const MAX_RECIPES: usize = 64;

/// Grid characters with a meaning of their own; a `[legend]` may not redefine them.
const RESERVED: &str = " -/*tlopSD[";

/// A grid cell: column `x`, row `y` (the top row is `y = 0`). Ordered in reading order (by row,
/// then column).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Pos {
    /// Column.
    pub x: u16,
    /// Row, top is 0.
    pub y: u16,
}

impl Pos {
    /// The cell at column `x`, row `y`.
    pub const fn new(x: u16, y: u16) -> Self {
        Self { x, y }
    }

    /// The cell `(dx, dy)` away, if its coordinates are non-negative (it may be off a grid).
    pub fn offset(self, dx: i32, dy: i32) -> Option<Pos> {
        let x = u16::try_from(i32::from(self.x) + dx).ok()?;
        let y = u16::try_from(i32::from(self.y) + dy).ok()?;
        Some(Pos { x, y })
    }

    /// The (up to four) cells sharing a side with it: up, down, left, right.
    pub fn neighbours(self) -> impl Iterator<Item = Pos> {
        [(0, -1), (0, 1), (-1, 0), (1, 0)].into_iter().filter_map(move |(dx, dy)| self.offset(dx, dy))
    }

    /// Manhattan distance.
    pub fn manhattan(self, other: Pos) -> u32 {
        u32::from(self.x.abs_diff(other.x)) + u32::from(self.y.abs_diff(other.y))
    }
}

impl PartialOrd for Pos {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Pos {
    fn cmp(&self, other: &Self) -> Ordering {
        (self.y, self.x).cmp(&(other.y, other.x))
    }
}

impl fmt::Display for Pos {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "({}, {})", self.x, self.y)
    }
}

/// What a grid cell is. Everything but [`CellKind::Floor`] (and an open [`CellKind::Door`]) is
/// walked *into* to interact with it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum CellKind {
    /// Walkable floor (` `).
    Floor,
    /// A door (`D`): floor when an agent plays alone, a wall that holds nothing in team play.
    Door,
    /// A counter (`-`, and the counters under `t` `l` `o` `p` and legend characters); walls are
    /// counters too.
    Counter,
    /// A cutting board (`/`): chops a fresh choppable ingredient in the hand of whoever walks into it.
    CuttingBoard,
    /// The delivery window (`*`): takes a finished dish of a pending recipe.
    Delivery,
    /// A stove (`S`): a fresh cookable ingredient put on it cooks for the level's `cook_time`.
    Stove,
}

impl CellKind {
    /// Every kind.
    pub const ALL: [CellKind; 6] = [
        CellKind::Floor,
        CellKind::Door,
        CellKind::Counter,
        CellKind::CuttingBoard,
        CellKind::Delivery,
        CellKind::Stove,
    ];

    /// Whether objects can stand on it (counter, cutting board, stove).
    pub const fn holds_objects(self) -> bool {
        matches!(self, CellKind::Counter | CellKind::CuttingBoard | CellKind::Stove)
    }

    /// Its grid character.
    pub const fn char(self) -> char {
        match self {
            CellKind::Floor => ' ',
            CellKind::Door => 'D',
            CellKind::Counter => '-',
            CellKind::CuttingBoard => '/',
            CellKind::Delivery => '*',
            CellKind::Stove => 'S',
        }
    }

    /// Its position in [`CellKind::ALL`].
    pub(crate) const fn index(self) -> usize {
        self as usize
    }
}

/// A parsed, validated level: the static kitchen and its initial contents.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Level {
    name: String,
    origin: String,
    width: u16,
    height: u16,
    cells: Vec<CellKind>,
    objects: Vec<(Pos, Object)>,
    recipes: Vec<Recipe>,
    starts: Vec<Pos>,
    cook_time: u16,
    legend: Vec<(char, Ingredient)>,
}

impl Level {
    /// Parse level text. `name` names the level and is what errors cite as its origin.
    pub fn parse(text: &str, name: &str) -> Result<Level, LevelError> {
        parse(text, name, name)
    }

    /// Read and parse a level file; its name is the file stem and errors cite the path.
    pub fn load(path: impl AsRef<Path>) -> Result<Level, LevelError> {
        let path = path.as_ref();
        let bytes = crate::input::read_limited(path, crate::input::LEVEL)?;
        let text = String::from_utf8(bytes).map_err(|_| LevelError::Io {
            path: path.to_path_buf(),
            source: std::io::Error::new(std::io::ErrorKind::InvalidData, "stream did not contain valid UTF-8"),
        })?;
        let name = path.file_stem().map_or_else(|| "level".to_owned(), |s| s.to_string_lossy().into_owned());
        parse(&text, &name, &path.display().to_string())
    }

    /// Every level of `path`: the file itself, or each file of the folder in name order.
    pub fn load_all(path: impl AsRef<Path>) -> Result<Vec<Level>, LevelError> {
        Level::files(path.as_ref())?.iter().map(Level::load).collect()
    }

    /// The level files [`Level::load_all`] reads: `path` itself, or a folder's files sorted by
    /// name.
    pub fn files(path: &Path) -> Result<Vec<std::path::PathBuf>, LevelError> {
        if !path.is_dir() {
            return Ok(vec![path.to_path_buf()]);
        }
        let io = |source| LevelError::Io { path: path.to_path_buf(), source };
        let mut files: Vec<std::path::PathBuf> =
            fs::read_dir(path).map_err(io)?.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.is_file()).collect();
        files.sort();
        if files.is_empty() {
            return Err(LevelError::Empty { path: path.to_path_buf() });
        }
        Ok(files)
    }

    /// Parse level text with an explicit name and origin (what errors cite, e.g. a path).
    pub fn parse_with_origin(text: &str, name: &str, origin: &str) -> Result<Level, LevelError> {
        parse(text, name, origin)
    }

    /// The level's name (file stem, or the name it was parsed under).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Where it came from, as errors cite it.
    pub fn origin(&self) -> &str {
        &self.origin
    }

    /// Grid width (the longest row).
    pub fn width(&self) -> u16 {
        self.width
    }

    /// Grid height (number of rows).
    pub fn height(&self) -> u16 {
        self.height
    }

    /// Whether `pos` is on the grid.
    pub fn contains(&self, pos: Pos) -> bool {
        pos.x < self.width && pos.y < self.height
    }

    /// Row-major index of `pos`, if it is on the grid.
    pub fn index(&self, pos: Pos) -> Option<usize> {
        self.contains(pos).then(|| usize::from(pos.y) * usize::from(self.width) + usize::from(pos.x))
    }

    /// The cell at row-major index `i` (no check that it is on the grid).
    pub fn pos_of(&self, i: usize) -> Pos {
        let w = usize::from(self.width.max(1));
        Pos::new((i % w) as u16, (i / w) as u16)
    }

    /// What the cell at `pos` is; `None` off the grid.
    pub fn kind(&self, pos: Pos) -> Option<CellKind> {
        self.index(pos).map(|i| self.cells[i])
    }

    /// Every cell's kind, row-major.
    pub fn cells(&self) -> &[CellKind] {
        &self.cells
    }

    /// The cells of `kind`, in reading order.
    pub fn cells_of_kind(&self, kind: CellKind) -> Vec<Pos> {
        self.cells.iter().enumerate().filter(|(_, &k)| k == kind).map(|(i, _)| self.pos_of(i)).collect()
    }

    /// The objects on counters at the start, in reading order.
    pub fn initial_objects(&self) -> &[(Pos, Object)] {
        &self.objects
    }

    /// The recipes to deliver, as listed (all of them must be delivered).
    pub fn recipes(&self) -> &[Recipe] {
        &self.recipes
    }

    /// Every start position listed; agent `i` starts at `starts()[i]`.
    pub fn starts(&self) -> &[Pos] {
        &self.starts
    }

    /// Steps an item needs on a stove.
    pub fn cook_time(&self) -> u16 {
        self.cook_time
    }

    /// The `[legend]` entries, as declared.
    pub fn legend(&self) -> &[(char, Ingredient)] {
        &self.legend
    }

    /// The grid character that places a fresh `ingredient` on a counter in this level.
    pub fn char_of(&self, ingredient: Ingredient) -> Option<char> {
        ingredient.builtin_char().or_else(|| self.legend.iter().find(|(_, i)| *i == ingredient).map(|(c, _)| *c))
    }

    /// The level in its file format; [`Level::parse`] of it gives back an equal level (up to
    /// name and origin).
    pub fn to_text(&self) -> String {
        let mut grid: Vec<Vec<char>> =
            (0..self.height).map(|y| (0..self.width).map(|x| self.cells[self.idx(x, y)].char()).collect()).collect();
        for (pos, obj) in &self.objects {
            let c = if obj.is_empty_plate() {
                'p'
            } else {
                obj.as_single().and_then(|i| self.char_of(i.ingredient)).unwrap_or('-')
            };
            grid[usize::from(pos.y)][usize::from(pos.x)] = c;
        }
        let mut out = String::new();
        for row in grid {
            out.extend(row);
            out.push('\n');
        }
        out.push('\n');
        for r in &self.recipes {
            out.push_str(r.name());
            out.push('\n');
        }
        out.push('\n');
        for s in &self.starts {
            let _ = writeln!(out, "{} {}", s.x, s.y);
        }
        if !self.legend.is_empty() {
            out.push_str("\n[legend]\n");
            for (c, i) in &self.legend {
                let _ = writeln!(out, "{c} {}", i.name());
            }
        }
        if self.cook_time != DEFAULT_COOK_TIME {
            let _ = write!(out, "\n[cook_time]\n{}\n", self.cook_time);
        }
        out
    }

    fn idx(&self, x: u16, y: u16) -> usize {
        usize::from(y) * usize::from(self.width) + usize::from(x)
    }
}

#[derive(Clone, Copy)]
struct Line<'a> {
    no: usize,
    text: &'a str,
}

impl Line<'_> {
    fn is_blank(&self) -> bool {
        self.text.trim().is_empty()
    }

    /// Whitespace-separated tokens with their 1-based character columns.
    fn tokens(&self) -> Vec<(usize, &str)> {
        let mut out = Vec::new();
        let mut start: Option<(usize, usize)> = None;
        for (col, (byte, ch)) in self.text.char_indices().enumerate() {
            match (ch.is_whitespace(), start) {
                (false, None) => start = Some((col + 1, byte)),
                (true, Some((c, b))) => {
                    out.push((c, &self.text[b..byte]));
                    start = None;
                }
                _ => {}
            }
        }
        if let Some((c, b)) = start {
            out.push((c, &self.text[b..]));
        }
        out
    }

    /// Column just past the last character.
    fn end_column(&self) -> usize {
        self.text.chars().count() + 1
    }
}

struct Section<'a> {
    header: Option<(Line<'a>, usize, &'a str)>,
    lines: Vec<Line<'a>>,
}

impl Section<'_> {
    fn first_line(&self) -> Line<'_> {
        self.header.map_or_else(|| self.lines[0], |(l, _, _)| l)
    }
}

struct Ctx<'a> {
    origin: &'a str,
}

/// Legend entries as `(char, ingredient, line)`.
type Legend = Vec<(char, Ingredient, usize)>;

impl Ctx<'_> {
    fn err(&self, line: usize, column: usize, msg: impl Into<String>) -> LevelError {
        LevelError::Format { origin: self.origin.to_owned(), line, column, msg: msg.into() }
    }
}

fn parse(text: &str, name: &str, origin: &str) -> Result<Level, LevelError> {
    let cx = Ctx { origin };
    let lines: Vec<Line> = text
        .split('\n')
        .enumerate()
        .map(|(i, t)| Line { no: i + 1, text: t.strip_suffix('\r').unwrap_or(t) })
        .collect();
    let last = lines.last().copied().unwrap_or(Line { no: 1, text: "" });
    let eof = |what: &str| cx.err(last.no, last.end_column(), format!("unexpected end of file: missing {what}"));

    let (grid_lines, rest) = split_grid(&lines);
    if grid_lines.is_empty() {
        return Err(eof("the grid"));
    }
    let mut sections = split_sections(&cx, rest)?.into_iter();
    let recipe_section = required_section(
        &cx,
        sections.next(),
        || eof("the recipe section (one recipe name a line, after a blank line)"),
        "expected the recipe section (one recipe name a line) before this header",
    )?;
    let agent_section = required_section(
        &cx,
        sections.next(),
        || eof("the agent start positions (`x y` lines, after a blank line)"),
        "expected the agent start positions (`x y` lines) before this header",
    )?;
    let (legend, cook_time) = parse_optional_sections(&cx, sections)?;

    let (width, height, cells, objects) = parse_grid(&cx, grid_lines, &legend)?;
    let mut level = Level {
        name: name.to_owned(),
        origin: origin.to_owned(),
        width,
        height,
        cells,
        objects,
        recipes: Vec::new(),
        starts: Vec::new(),
        cook_time: cook_time.unwrap_or(DEFAULT_COOK_TIME),
        legend: legend.iter().map(|&(c, i, _)| (c, i)).collect(),
    };
    level.recipes = parse_recipes(&cx, &recipe_section.lines, &level)?;
    level.starts = parse_starts(&cx, &agent_section.lines, &level)?;
    check_delivery_reachable(&cx, &level, grid_lines)?;
    Ok(level)
}

/// Refuse a level whose delivery windows no agent can ever reach: none has a floor or door cell
/// beside it that can be walked to from a start (doors open, as for one cook alone). Dishes
/// could never be delivered and every episode would fail.
fn check_delivery_reachable(cx: &Ctx, level: &Level, grid: &[Line]) -> Result<(), LevelError> {
    let windows = level.cells_of_kind(CellKind::Delivery);
    let Some(&first) = windows.first() else { return Ok(()) };
    let walkable = |p: Pos| matches!(level.kind(p), Some(CellKind::Floor | CellKind::Door));
    let mut seen = vec![false; level.cells().len()];
    let mut todo: Vec<Pos> = level.starts().to_vec();
    while let Some(p) = todo.pop() {
        let Some(i) = level.index(p) else { continue };
        if std::mem::replace(&mut seen[i], true) || !walkable(p) {
            continue;
        }
        todo.extend(p.neighbours());
    }
    let reached = |p: Pos| level.index(p).is_some_and(|i| seen[i] && walkable(p));
    if windows.iter().any(|w| w.neighbours().any(reached)) {
        return Ok(());
    }
    let line = grid.get(usize::from(first.y)).map_or(1, |l| l.no);
    Err(cx.err(
        line,
        usize::from(first.x) + 1,
        "no agent can reach the delivery window: no floor beside it leads to a start",
    ))
}

/// The grid lines and the lines after them. The grid runs from the first non-empty line to the
/// next empty one; a line of spaces is a row of floor there, as in gym-cooking.
fn split_grid<'l, 'a>(lines: &'l [Line<'a>]) -> (&'l [Line<'a>], &'l [Line<'a>]) {
    let mut k = 0;
    while k < lines.len() && lines[k].text.is_empty() {
        k += 1;
    }
    let grid_start = k;
    while k < lines.len() && !lines[k].text.is_empty() {
        k += 1;
    }
    (&lines[grid_start..k], &lines[k..])
}

/// Blank-line-separated sections; a `[name]` line opens a new one.
fn split_sections<'a>(cx: &Ctx, lines: &[Line<'a>]) -> Result<Vec<Section<'a>>, LevelError> {
    let mut sections: Vec<Section> = Vec::new();
    let mut open = false;
    for &line in lines {
        if line.is_blank() {
            open = false;
            continue;
        }
        let trimmed = line.text.trim_start();
        if trimmed.starts_with('[') {
            let col = line.text.chars().count() - trimmed.chars().count() + 1;
            let t = trimmed.trim_end();
            let Some(inner) = t.strip_prefix('[').and_then(|t| t.strip_suffix(']')) else {
                return Err(cx.err(line.no, col, format!("malformed section header `{t}` (expected `[name]`)")));
            };
            sections.push(Section { header: Some((line, col, inner.trim())), lines: Vec::new() });
            open = true;
            continue;
        }
        match sections.last_mut() {
            Some(s) if open => s.lines.push(line),
            _ => {
                sections.push(Section { header: None, lines: vec![line] });
                open = true;
            }
        }
    }
    Ok(sections)
}

/// A headerless section that must come next: `missing` when there is none, `expected` (at the
/// header) when a header comes first.
fn required_section<'a>(
    cx: &Ctx,
    section: Option<Section<'a>>,
    missing: impl FnOnce() -> LevelError,
    expected: &str,
) -> Result<Section<'a>, LevelError> {
    match section {
        None => Err(missing()),
        Some(s) if s.header.is_some() => Err(cx.err(s.first_line().no, 1, expected)),
        Some(s) => Ok(s),
    }
}

/// The optional sections after the agent positions, each at most once: the legend and the
/// cook time.
fn parse_optional_sections<'a>(
    cx: &Ctx,
    sections: impl Iterator<Item = Section<'a>>,
) -> Result<(Legend, Option<u16>), LevelError> {
    let mut legend: Legend = Vec::new();
    let mut cook_time: Option<u16> = None;
    let mut seen: Vec<(&str, usize)> = Vec::new();
    for s in sections {
        let Some((hline, hcol, hname)) = s.header else {
            let l = s.first_line();
            return Err(cx.err(
                l.no,
                1,
                "unexpected line: sections after the agent positions must start with a header, `[legend]` or `[cook_time]`",
            ));
        };
        if let Some((_, prev)) = seen.iter().find(|(n, _)| *n == hname) {
            return Err(cx.err(hline.no, hcol, format!("section `[{hname}]` already given on line {prev}")));
        }
        seen.push((hname, hline.no));
        match hname {
            "legend" => parse_legend(cx, &s.lines, &mut legend)?,
            "cook_time" => cook_time = Some(parse_cook_time(cx, hline, &s.lines)?),
            _ => {
                return Err(cx.err(
                    hline.no,
                    hcol,
                    format!("unknown section `[{hname}]` (known: `[legend]`, `[cook_time]`)"),
                ))
            }
        }
    }
    Ok((legend, cook_time))
}

fn parse_legend(cx: &Ctx, lines: &[Line], legend: &mut Vec<(char, Ingredient, usize)>) -> Result<(), LevelError> {
    for line in lines {
        let toks = line.tokens();
        let [(ccol, ctok), (icol, itok)] = toks[..] else {
            let col = toks.get(2).map_or(1, |t| t.0);
            return Err(cx.err(line.no, col, "a legend line is `<char> <ingredient>`, e.g. `k patty`"));
        };
        let mut chars = ctok.chars();
        let (Some(c), None) = (chars.next(), chars.next()) else {
            return Err(cx.err(line.no, ccol, format!("legend key `{ctok}` must be a single character")));
        };
        if RESERVED.contains(c) {
            return Err(cx.err(
                line.no,
                ccol,
                format!("legend character `{c}` clashes with a built-in grid character (reserved: `-/*tlopSD[`)"),
            ));
        }
        if let Some((_, _, prev)) = legend.iter().find(|(k, _, _)| *k == c) {
            return Err(cx.err(line.no, ccol, format!("legend character `{c}` already declared on line {prev}")));
        }
        let Some(ingredient) = Ingredient::from_name(itok) else {
            let known: Vec<&str> = Ingredient::ALL.iter().map(|i| i.name()).collect();
            return Err(cx.err(line.no, icol, format!("unknown ingredient `{itok}` (known: {})", known.join(", "))));
        };
        legend.push((c, ingredient, line.no));
    }
    Ok(())
}

fn parse_cook_time(cx: &Ctx, header: Line, lines: &[Line]) -> Result<u16, LevelError> {
    let Some(line) = lines.first() else {
        return Err(cx.err(header.no, header.end_column(), "`[cook_time]` needs one integer on the next line"));
    };
    if let Some(extra) = lines.get(1) {
        return Err(cx.err(extra.no, 1, "`[cook_time]` takes a single integer"));
    }
    let toks = line.tokens();
    let [(col, tok)] = toks[..] else {
        let col = toks.get(1).map_or(1, |t| t.0);
        return Err(cx.err(line.no, col, "`[cook_time]` takes a single integer"));
    };
    match tok.parse::<u16>() {
        Ok(t) if (1..=MAX_COOK_TIME).contains(&t) => Ok(t),
        _ => Err(cx.err(line.no, col, format!("cook time `{tok}` is not an integer from 1 to {MAX_COOK_TIME}"))),
    }
}

type Grid = (u16, u16, Vec<CellKind>, Vec<(Pos, Object)>);

fn parse_grid(cx: &Ctx, rows: &[Line], legend: &[(char, Ingredient, usize)]) -> Result<Grid, LevelError> {
    if rows.len() > MAX_SIDE {
        return Err(cx.err(rows[MAX_SIDE].no, 1, format!("the grid has more than {MAX_SIDE} rows")));
    }
    let mut width = 0;
    for row in rows {
        let n = row.text.chars().count();
        if n > MAX_SIDE {
            return Err(cx.err(row.no, MAX_SIDE + 1, format!("grid row longer than {MAX_SIDE} columns")));
        }
        width = width.max(n);
    }
    let height = rows.len();
    let mut cells = vec![CellKind::Floor; width * height];
    let mut objects = Vec::new();
    for (y, row) in rows.iter().enumerate() {
        for (x, ch) in row.text.chars().enumerate() {
            let pos = Pos::new(x as u16, y as u16);
            let (kind, obj) = match ch {
                ' ' => (CellKind::Floor, None),
                '-' => (CellKind::Counter, None),
                '/' => (CellKind::CuttingBoard, None),
                '*' => (CellKind::Delivery, None),
                'S' => (CellKind::Stove, None),
                'D' => (CellKind::Door, None),
                'p' => (CellKind::Counter, Some(Object::plate())),
                't' => (CellKind::Counter, Some(Object::fresh(Ingredient::Tomato))),
                'l' => (CellKind::Counter, Some(Object::fresh(Ingredient::Lettuce))),
                'o' => (CellKind::Counter, Some(Object::fresh(Ingredient::Onion))),
                c => match legend.iter().find(|(k, _, _)| *k == c) {
                    Some(&(_, i, _)) => (CellKind::Counter, Some(Object::fresh(i))),
                    None => {
                        let shown = if c.is_control() { c.escape_default().to_string() } else { c.to_string() };
                        return Err(cx.err(
                            row.no,
                            x + 1,
                            format!(
                                "unknown grid character `{shown}` (built-in: `-/*tlopSD` and space; declare ingredients in a `[legend]` section)"
                            ),
                        ));
                    }
                },
            };
            cells[y * width + x] = kind;
            if let Some(o) = obj {
                objects.push((pos, o));
            }
        }
    }
    Ok((width as u16, height as u16, cells, objects))
}

fn parse_recipes(cx: &Ctx, lines: &[Line], level: &Level) -> Result<Vec<Recipe>, LevelError> {
    let mut recipes = Vec::new();
    let count = |kind: CellKind| level.cells.iter().filter(|&&k| k == kind).count();
    let plates = level.objects.iter().filter(|(_, o)| o.is_empty_plate()).count();
    let mut needed = [0usize; Ingredient::ALL.len()];
    for line in lines {
        let toks = line.tokens();
        let [(col, name)] = toks[..] else {
            let col = toks.get(1).map_or(1, |t| t.0);
            return Err(cx.err(line.no, col, "one recipe name a line"));
        };
        let Some(recipe) = Recipe::from_name(name) else {
            let known: Vec<&str> = Recipe::ALL.iter().map(|r| r.name()).collect();
            return Err(cx.err(line.no, col, format!("unknown recipe `{name}` (known: {})", known.join(", "))));
        };
        if recipes.len() == MAX_RECIPES {
            return Err(cx.err(line.no, col, format!("more than {MAX_RECIPES} recipes")));
        }
        recipes.push(recipe);
        let lacks = |what: &str| cx.err(line.no, col, format!("recipe {recipe} needs {what}, but the level has none"));
        if count(CellKind::Delivery) == 0 {
            return Err(lacks("a delivery window (`*`)"));
        }
        if plates < recipes.len() {
            return Err(cx.err(
                line.no,
                col,
                format!("{} recipe(s) need a plate each, but the level has {plates} plate(s) (`p`)", recipes.len()),
            ));
        }
        for &ing in recipe.ingredients() {
            match ing.process() {
                Process::Chop if count(CellKind::CuttingBoard) == 0 => {
                    return Err(lacks(&format!("a cutting board (`/`) for {ing}")))
                }
                Process::Cook if count(CellKind::Stove) == 0 => return Err(lacks(&format!("a stove (`S`) for {ing}"))),
                _ => {}
            }
        }
        for &ing in recipe.ingredients() {
            let n = &mut needed[ing as usize];
            *n += 1;
            let have = level.objects.iter().filter(|(_, o)| o.as_single().is_some_and(|i| i.ingredient == ing)).count();
            if have < *n {
                let how = level.char_of(ing).map_or_else(
                    || format!("declare a character for it in `[legend]`, e.g. `k {}`", ing.name()),
                    |c| format!("`{c}`"),
                );
                return Err(cx.err(
                    line.no,
                    col,
                    format!("recipe {recipe} needs {} {ing} in all, but the level has {have} ({how})", *n),
                ));
            }
        }
    }
    if recipes.is_empty() {
        let l = lines.first().map_or(1, |l| l.no);
        return Err(cx.err(l, 1, "no recipes"));
    }
    Ok(recipes)
}

fn parse_starts(cx: &Ctx, lines: &[Line], level: &Level) -> Result<Vec<Pos>, LevelError> {
    let mut starts: Vec<(Pos, usize)> = Vec::new();
    for line in lines {
        let toks = line.tokens();
        let [(xcol, xtok), (ycol, ytok)] = toks[..] else {
            let col = toks.get(2).map_or(1, |t| t.0);
            return Err(cx.err(line.no, col, "an agent start position is `x y` (two integers)"));
        };
        let coord = |col: usize, tok: &str, axis: &str| {
            tok.parse::<u16>()
                .map_err(|_| cx.err(line.no, col, format!("{axis} coordinate `{tok}` is not a non-negative integer")))
        };
        let pos = Pos::new(coord(xcol, xtok, "x")?, coord(ycol, ytok, "y")?);
        let Some(kind) = level.kind(pos) else {
            return Err(cx.err(
                line.no,
                xcol,
                format!("agent start {pos} is off the grid ({} wide, {} high)", level.width, level.height),
            ));
        };
        if kind != CellKind::Floor {
            let what = format!("{kind:?}").to_lowercase();
            return Err(cx.err(
                line.no,
                xcol,
                format!("agent start {pos} is on a {what} (`{}`), not floor", kind.char()),
            ));
        }
        if let Some((_, prev)) = starts.iter().find(|(p, _)| *p == pos) {
            return Err(cx.err(line.no, xcol, format!("agent start {pos} already listed on line {prev}")));
        }
        starts.push((pos, line.no));
    }
    if starts.is_empty() {
        let l = lines.first().map_or(1, |l| l.no);
        return Err(cx.err(l, 1, "no agent start positions"));
    }
    Ok(starts.into_iter().map(|(p, _)| p).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    const TINY: &str = "-t-\n/ *\n-p-\n\nSimpleTomato\n\n1 1\n";

    #[test]
    fn parses_a_tiny_level() {
        let l = Level::parse(TINY, "tiny").unwrap();
        assert_eq!((l.width(), l.height()), (3, 3));
        assert_eq!(l.kind(Pos::new(0, 1)), Some(CellKind::CuttingBoard));
        assert_eq!(l.kind(Pos::new(2, 1)), Some(CellKind::Delivery));
        assert_eq!(l.initial_objects().len(), 2);
        assert_eq!(l.starts(), &[Pos::new(1, 1)]);
        assert_eq!(l.cook_time(), DEFAULT_COOK_TIME);
    }

    #[test]
    fn round_trips_through_text() {
        let text = "-k-S\n/  *\n-p-t\n\nSimpleTomato\n\n1 1\n2 1\n\n[legend]\nk patty\n\n[cook_time]\n7\n";
        let l = Level::parse(text, "a").unwrap();
        assert_eq!(l.cook_time(), 7);
        let again = Level::parse(&l.to_text(), "a").unwrap();
        assert_eq!(l, again);
    }

    #[test]
    fn tokens_carry_columns() {
        let l = Line { no: 1, text: "  ab  c" };
        assert_eq!(l.tokens(), vec![(3, "ab"), (7, "c")]);
    }

    #[test]
    fn short_rows_are_padded_with_floor() {
        let l = Level::parse("-t-\n/\n-p-*\n\nSimpleTomato\n\n1 1\n", "pad").unwrap();
        assert_eq!(l.width(), 4);
        assert_eq!(l.kind(Pos::new(3, 1)), Some(CellKind::Floor));
    }
}
