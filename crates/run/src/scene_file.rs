//! Scene files: TOML that maps onto [`SceneFile`], with `--set` overrides,
//! checked completely (syntax, unknown keys, types, ranges) before anything
//! runs, every error naming the file, the key and its line.

use std::path::{Path, PathBuf};

use std::sync::OnceLock;

use edisks_engine::{ErrorTarget, ResolvedScene, Scene, SceneError, SystemInfo};
use edisks_observables::{Observables as ObservablesSet, ObservablesSpec};
use serde::de::{self, DeserializeSeed, IntoDeserializer, MapAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize};
use toml::{Table, Value};

use crate::error::{Result, input, input_at};
use crate::locate::Source;
use crate::overrides::Override;
use crate::trajectory::TrajectorySpec;

/// A scene file: the engine's [`Scene`], whose sections (`box`, `gravity`,
/// `collisions`, `start`, `run`) sit at the top level of the file beside
/// two of the run's own, `observables` and `output`.
///
/// Written as one flat table. Read by [`Deserialize`] below rather than
/// `#[serde(flatten)]`: flatten buffers the engine's sections, which loses
/// the key path of an error inside them (and with it the `file:line`) and
/// cannot refuse unknown keys.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SceneFile {
    /// The engine's part: box, gravity, collisions, start, run.
    #[serde(flatten)]
    pub scene: Scene,
    /// What to measure.
    pub observables: ObservablesSpec,
    /// Files beyond the results: trajectories. Absent from summaries and
    /// checkpoints when empty, so runs without it write what they always did.
    #[serde(skip_serializing_if = "OutputSpec::is_empty")]
    pub output: OutputSpec,
}

/// The run's own sections, beside the engine's; both default when absent.
const RUN_SECTIONS: [&str; 2] = ["observables", "output"];

/// The top-level keys of a scene file: the engine's sections (as [`Scene`]
/// names them), then the run's.
fn sections() -> &'static [&'static str] {
    static ALL: OnceLock<Vec<&'static str>> = OnceLock::new();
    ALL.get_or_init(|| {
        let mut all = struct_fields::<Scene>().to_vec();
        all.extend(RUN_SECTIONS);
        all
    })
}

/// The field names a derived `Deserialize` expects, asked of the derive
/// itself (it hands them to `deserialize_struct`), so that they are not
/// written down twice.
fn struct_fields<'de, T: Deserialize<'de>>() -> &'static [&'static str] {
    #[derive(Debug)]
    struct Asked(Option<&'static [&'static str]>);
    impl std::fmt::Display for Asked {
        fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("not a struct")
        }
    }
    impl std::error::Error for Asked {}
    impl de::Error for Asked {
        fn custom<M: std::fmt::Display>(_: M) -> Self {
            Asked(None)
        }
    }
    struct Ask;
    impl<'de> Deserializer<'de> for Ask {
        type Error = Asked;
        fn deserialize_any<V: Visitor<'de>>(self, _: V) -> Result<V::Value, Asked> {
            Err(Asked(None))
        }
        fn deserialize_struct<V: Visitor<'de>>(
            self,
            _: &'static str,
            fields: &'static [&'static str],
            _: V,
        ) -> Result<V::Value, Asked> {
            Err(Asked(Some(fields)))
        }
        serde::forward_to_deserialize_any! {
            bool i8 i16 i32 i64 i128 u8 u16 u32 u64 u128 f32 f64 char str string
            bytes byte_buf option unit unit_struct newtype_struct seq tuple
            tuple_struct map enum identifier ignored_any
        }
    }
    match T::deserialize(Ask) {
        Err(Asked(Some(fields))) => fields,
        _ => &[],
    }
}

impl<'de> Deserialize<'de> for SceneFile {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = SceneFile;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("struct SceneFile")
            }
            fn visit_map<A: MapAccess<'de>>(
                self,
                map: A,
            ) -> std::result::Result<SceneFile, A::Error> {
                let mut keys = Sections {
                    map,
                    observables: None,
                    output: None,
                };
                let scene = Scene::deserialize(de::value::MapAccessDeserializer::new(&mut keys))?;
                Ok(SceneFile {
                    scene,
                    observables: keys.observables.unwrap_or_default(),
                    output: keys.output.unwrap_or_default(),
                })
            }
        }
        d.deserialize_map(V)
    }
}

/// The scene file's map as the engine's [`Scene`] sees it: the run's
/// sections are taken out on the way (each read from the input's own map,
/// so an error inside one keeps its key path, as do the engine's), and a
/// key that is neither is refused naming every section.
struct Sections<A> {
    map: A,
    observables: Option<ObservablesSpec>,
    output: Option<OutputSpec>,
}

impl<'de, A: MapAccess<'de>> MapAccess<'de> for &mut Sections<A> {
    type Error = A::Error;

    fn next_key_seed<K: DeserializeSeed<'de>>(
        &mut self,
        seed: K,
    ) -> std::result::Result<Option<K::Value>, A::Error> {
        loop {
            let Some(key) = self.map.next_key::<String>()? else {
                return Ok(None);
            };
            match key.as_str() {
                "observables" if self.observables.is_some() => {
                    return Err(de::Error::duplicate_field("observables"));
                }
                "output" if self.output.is_some() => {
                    return Err(de::Error::duplicate_field("output"));
                }
                "observables" => self.observables = Some(self.map.next_value()?),
                "output" => self.output = Some(self.map.next_value()?),
                k if !sections().contains(&k) => {
                    return Err(de::Error::unknown_field(k, sections()));
                }
                _ => return seed.deserialize(key.into_deserializer()).map(Some),
            }
        }
    }

    fn next_value_seed<V: DeserializeSeed<'de>>(
        &mut self,
        seed: V,
    ) -> std::result::Result<V::Value, A::Error> {
        self.map.next_value_seed(seed)
    }
}

/// `[output]`: what a run writes besides its results.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Frames during production, off unless given.
    #[serde(default)]
    pub trajectory: Option<TrajectorySpec>,
}

impl OutputSpec {
    /// Nothing asked for.
    pub fn is_empty(&self) -> bool {
        self.trajectory.is_none()
    }
}

/// A scene file read, overridden and validated.
#[derive(Clone, Debug)]
pub struct LoadedScene {
    /// The scene as run (after overrides).
    file: SceneFile,
    /// Its engine part as the engine checked it: what the run builds.
    resolved: ResolvedScene,
    /// The source text, for pointing at lines.
    pub source: Source,
    /// The overrides applied.
    pub overrides: Vec<Override>,
    /// The scene file's path.
    pub path: PathBuf,
}

impl LoadedScene {
    /// The scene as run (after overrides).
    pub fn file(&self) -> &SceneFile {
        &self.file
    }

    /// Its engine part, resolved and checked once by the engine in
    /// [`validate`]: the value the run's build takes (its scene is
    /// `file().scene`).
    pub fn resolved(&self) -> &ResolvedScene {
        &self.resolved
    }

    /// The facts observers need, as the engine will report them.
    pub fn info(&self) -> SystemInfo {
        self.resolved.info()
    }

    /// Where `key` came from: `file:line`, or the override that set it.
    pub fn at(&self, key: &str) -> String {
        locate(&self.source, &self.overrides, key)
    }

    /// The folder that relative paths in the scene are relative to.
    pub fn folder(&self) -> PathBuf {
        self.path
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_default()
    }
}

fn locate(source: &Source, overrides: &[Override], key: &str) -> String {
    // The last override wins, as in apply order.
    if let Some(o) = overrides.iter().rev().find(|o| o.covers(key)) {
        return format!("{} (--set {})", source.label, o.display());
    }
    // A key missing from a table that only an override made.
    if let Some((table, _)) = key.rsplit_once('.')
        && !source.defines(table)
        && let Some(o) = overrides.iter().rev().find(|o| o.covers_inside(table))
    {
        return format!("{} (--set {})", source.label, o.display());
    }
    source.at(key)
}

/// Reads `path`, applies `sets` and validates everything.
pub fn load(path: &Path, sets: &[String]) -> Result<LoadedScene> {
    let label = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| input(format!("{label}: cannot read the scene file: {e}")))?;
    let source = Source { label, text };
    let overrides = sets
        .iter()
        .map(|s| Override::parse(s))
        .collect::<Result<Vec<_>>>()?;
    let mut table: Table = toml::from_str(&source.text).map_err(|e| {
        let at = match e.span() {
            Some(span) => format!("{}:{}", source.label, source.line_at(span.start)),
            None => source.label.clone(),
        };
        input(format!("{at}: invalid TOML: {}", e.message().trim()))
    })?;
    for o in &overrides {
        o.apply(&mut table)?;
    }
    let file = deserialize(&table, &source, &overrides)?;
    validate(file, source, overrides, path)
}

/// Validates a scene file that is already typed (e.g. from a checkpoint).
pub fn validate(
    file: SceneFile,
    source: Source,
    overrides: Vec<Override>,
    path: &Path,
) -> Result<LoadedScene> {
    let at = |key: &str| locate(&source, &overrides, key);
    let resolved = file
        .scene
        .resolve()
        .map_err(|e: SceneError| input_at(e.key(), format!("{}: {e}", at(e.key()))))?;
    let run = &file.scene.run;
    if run.production_collisions_per_particle.is_none() && run.production_time.is_none() {
        return Err(input_at(
            "run",
            format!(
                "{}: missing key run.production_collisions_per_particle or run.production_time \
             (the length of the measured part of the run)",
                at("run")
            ),
        ));
    }
    if let Some(t) = &file.output.trajectory
        && let Err((key, msg)) = t.validate()
    {
        return Err(input_at(key, format!("{}: {msg}", at(key))));
    }
    let info = resolved.info();
    file.observables
        .validate(&info)
        .map_err(|e| input_at(e.key(), format!("{}: {e}", at(e.key()))))?;
    validate_until(&file, &info, &at)?;
    Ok(LoadedScene {
        file,
        resolved,
        source,
        overrides,
        path: path.to_path_buf(),
    })
}

/// `run.until`: names the observables report with a blocked error,
/// positive targets, and minimum lengths within the maximum.
fn validate_until(file: &SceneFile, info: &SystemInfo, at: &dyn Fn(&str) -> String) -> Result<()> {
    let run = &file.scene.run;
    let mins = [
        (
            "run.until_min_collisions_per_particle",
            run.until_min_collisions_per_particle,
            "run.production_collisions_per_particle",
            run.production_collisions_per_particle,
        ),
        (
            "run.until_min_time",
            run.until_min_time,
            "run.production_time",
            run.production_time,
        ),
    ];
    let Some(until) = &run.until else {
        if let Some((key, ..)) = mins.iter().find(|m| m.1.is_some()) {
            return Err(input_at(
                key,
                format!(
                    "{}: {key} is the minimum length of run.until, which is not given",
                    at(key)
                ),
            ));
        }
        return Ok(());
    };
    if until.is_empty() {
        return Err(input_at(
            "run.until",
            format!(
                "{}: run.until names no estimate (e.g. run.until = {{ a_max = 0.005 }})",
                at("run.until")
            ),
        ));
    }
    let names = ObservablesSet::assessable(&file.observables, info);
    for (name, target) in until {
        let key = format!("run.until.{name}");
        if !names.contains(&name.as_str()) {
            return Err(input_at(
                &key,
                format!(
                    "{}: {key}: not an estimate run.until can name in this scene (one with a \
                     block-average error among the measurements asked for): {}",
                    at(&key),
                    names.join(", ")
                ),
            ));
        }
        let parts = match target {
            ErrorTarget::Relative(r) => vec![(key.clone(), *r)],
            ErrorTarget::Bounds { rel, abs } => [("rel", *rel), ("abs", *abs)]
                .into_iter()
                .filter_map(|(p, v)| Some((format!("{key}.{p}"), v?)))
                .collect(),
        };
        for (key, v) in parts {
            if !(v.is_finite() && v > 0.0) {
                return Err(input_at(
                    &key,
                    format!(
                        "{}: {key} = {v} is out of range: allowed is a finite number > 0",
                        at(&key)
                    ),
                ));
            }
        }
    }
    for (key, min, max_key, max) in mins {
        let Some(min) = min else { continue };
        if !(min.is_finite() && min >= 0.0) {
            return Err(input_at(
                key,
                format!(
                    "{}: {key} = {min} is out of range: allowed is a finite number >= 0",
                    at(key)
                ),
            ));
        }
        if let Some(max) = max
            && min > max
        {
            return Err(input_at(
                key,
                format!(
                    "{}: {key} = {min} is more than the maximum {max_key} = {max}",
                    at(key)
                ),
            ));
        }
    }
    Ok(())
}

fn deserialize(table: &Table, source: &Source, overrides: &[Override]) -> Result<SceneFile> {
    let file: SceneFile = Value::Table(table.clone()).try_into().map_err(|e| {
        let (key, mut message) = describe_de_error(&e);
        if message == "missing field `rule`" {
            message.push_str(
                " (a [box.floor] or [box.top] table names its rule first, e.g. rule = \"thermal\")",
            );
        }
        let at = locate(source, overrides, &key);
        if key.is_empty() {
            input(format!("{at}: {message}"))
        } else {
            input_at(&key, format!("{at}: {key}: {message}"))
        }
    })?;
    // serde ignores extra keys in some places despite deny_unknown_fields
    // (e.g. the unit variant `box.floor.rule = "specular"`): every key of the
    // input must survive a round trip, or it was not understood.
    // (Best effort: a scene that does not serialise back is not checked.)
    if let Ok(echo) = Table::try_from(&file)
        && let Some(key) = first_ignored_key(table, &echo, "")
    {
        let at = locate(source, overrides, &key);
        return Err(input_at(
            &key,
            format!("{at}: {key}: unknown key (not used by this scene)"),
        ));
    }
    Ok(file)
}

/// The dotted key a deserialisation error is about, and its message.
/// toml reports the path only in its Display form ("... in `a.b`").
fn describe_de_error(e: &toml::de::Error) -> (String, String) {
    let message = e.message().trim().to_string();
    let shown = e.to_string();
    let mut key = shown
        .lines()
        .rev()
        .find_map(|l| l.trim().strip_prefix("in `")?.strip_suffix('`'))
        .unwrap_or("")
        .to_string();
    for prefix in ["unknown field `", "missing field `"] {
        if let Some(rest) = message.strip_prefix(prefix)
            && let Some((field, _)) = rest.split_once('`')
        {
            key = if key.is_empty() {
                field.to_string()
            } else {
                format!("{key}.{field}")
            };
        }
    }
    (key, message)
}

fn first_ignored_key(input: &Table, echo: &Table, prefix: &str) -> Option<String> {
    for (k, v) in input {
        let path = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        match (v, echo.get(k)) {
            // An empty table names no key (`[output]` with nothing in it).
            (Value::Table(a), None) if a.is_empty() => {}
            (_, None) => return Some(path),
            (Value::Table(a), Some(Value::Table(b))) => {
                if let Some(found) = first_ignored_key(a, b, &path) {
                    return Some(found);
                }
            }
            _ => {}
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load_text(text: &str, sets: &[&str]) -> Result<LoadedScene> {
        // A folder per text, so that removing it never races another test.
        let key = fnv(text, sets);
        let dir =
            std::env::temp_dir().join(format!("edisks-scene-test-{}-{key:x}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("scene.toml");
        std::fs::write(&path, text).unwrap();
        let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        let r = load(&path, &sets);
        std::fs::remove_file(&path).ok();
        std::fs::remove_dir(&dir).ok();
        r
    }

    fn fnv(text: &str, sets: &[&str]) -> u64 {
        crate::checksum::fnv1a64(format!("{text}{sets:?}").as_bytes())
    }

    const GOOD: &str = "[box]\nwidth = 10\nlayers = 2\n\n[gravity]\nlambda = 25\n\n[collisions]\nrestitution = 0.9\n\n[run]\nproduction_time = 10\n";

    fn msg(r: Result<LoadedScene>) -> String {
        let e = r.unwrap_err();
        assert!(e.is_input(), "{e}");
        e.to_string()
    }

    #[test]
    fn the_sections_are_the_engines_then_the_runs() {
        assert_eq!(
            sections(),
            [
                "box",
                "gravity",
                "collisions",
                "start",
                "run",
                "observables",
                "output"
            ]
        );
    }

    #[test]
    fn a_scene_file_is_one_flat_table_in_json_as_in_toml() {
        let text = format!("{GOOD}\n[output.trajectory]\ninterval = 2\n");
        let file = load_text(&text, &[]).unwrap().file().clone();
        let shown = serde_json::to_string(&file).unwrap();
        let at = |key: &str| shown.find(&format!("\"{key}\":")).unwrap();
        assert!(shown.starts_with("{\"box\":{"), "{shown}");
        assert!(at("box") < at("gravity") && at("gravity") < at("collisions"));
        assert!(at("collisions") < at("start") && at("start") < at("run"));
        assert!(at("run") < at("observables") && at("observables") < at("output"));
        let json: serde_json::Value = serde_json::from_str(&shown).unwrap();
        let back: SceneFile = serde_json::from_value(json.clone()).unwrap();
        assert_eq!(back, file);
        let mut extra = json;
        extra["bogus"] = 1.into();
        let e = serde_json::from_value::<SceneFile>(extra).unwrap_err();
        assert!(e.to_string().starts_with("unknown field `bogus`"), "{e}");
        // Without [output] nothing of it is written (summaries unchanged).
        let plain = serde_json::to_value(load_text(GOOD, &[]).unwrap().file()).unwrap();
        assert!(plain.get("output").is_none(), "{plain}");
    }

    #[test]
    fn an_empty_output_table_was_refused_as_an_unknown_key() {
        let text = format!("{GOOD}\n[output]\n");
        let s = load_text(&text, &[]).unwrap();
        assert!(s.file().output.is_empty());
        let e = msg(load_text(&text, &["output.trajectory.interval=0"]));
        assert!(
            e.contains("output.trajectory.interval = 0 is out of range"),
            "{e}"
        );
    }

    #[test]
    fn a_good_scene_loads_and_overrides_apply() {
        let s = load_text(GOOD, &["gravity.lambda=50", "box.floor.rule=specular"]).unwrap();
        assert_eq!(s.resolved().geometry().n, 20);
        assert!((s.resolved().geometry().g - 0.02).abs() < 1e-15);
        assert_eq!(
            s.file().scene.domain.floor,
            edisks_engine::FloorSpec::Specular
        );
    }

    #[test]
    fn out_of_range_names_file_line_key_and_range() {
        let m = msg(load_text(&GOOD.replace("0.9", "1.5"), &[]));
        assert!(
            m.ends_with(".toml:9: collisions.restitution = 1.5 is out of range: allowed is (0, 1]"),
            "{m}"
        );
    }

    #[test]
    fn an_override_is_named_instead_of_a_line() {
        let m = msg(load_text(GOOD, &["collisions.restitution=0"]));
        assert!(
            m.contains("(--set collisions.restitution=0): collisions.restitution = 0"),
            "{m}"
        );
    }

    #[test]
    fn unknown_keys_are_refused_with_their_line() {
        let m = msg(load_text(
            &GOOD.replace("layers = 2", "layers = 2\nlayer = 3"),
            &[],
        ));
        assert!(
            m.contains(".toml:4: box.layer: unknown field `layer`"),
            "{m}"
        );
        let m = msg(load_text(
            &format!("{GOOD}[box.floor]\nrule = \"specular\"\ntemperature = 2\n"),
            &[],
        ));
        assert!(
            m.contains(".toml:15: box.floor.temperature: unknown key"),
            "{m}"
        );
        let m = msg(load_text(GOOD, &["run.sed=3"]));
        assert!(
            m.contains("(--set run.sed=3): run.sed: unknown field"),
            "{m}"
        );
    }

    #[test]
    fn wrong_types_are_refused_with_their_line() {
        let m = msg(load_text(
            &GOOD.replace("lambda = 25", "lambda = \"big\""),
            &[],
        ));
        assert!(
            m.contains(".toml:6: gravity.lambda: invalid type: string \"big\""),
            "{m}"
        );
    }

    #[test]
    fn syntax_errors_have_a_line() {
        let m = msg(load_text(
            &GOOD.replace("lambda = 25", "lambda = = 25"),
            &[],
        ));
        assert!(m.contains(".toml:6: invalid TOML"), "{m}");
    }

    #[test]
    fn a_run_needs_a_production_length() {
        let m = msg(load_text(
            &GOOD.replace("production_time = 10", "seed = 2"),
            &[],
        ));
        assert!(m.contains(".toml:11: missing key run.production"), "{m}");
    }

    #[test]
    fn until_parses_in_the_file_and_as_an_override() {
        let text = GOOD.replace(
            "production_time = 10",
            "production_time = 10\nuntil = { a_max = 0.02, mu = { abs = 1e-4 } }",
        );
        let s = load_text(&text, &[]).unwrap();
        let until = s.file().scene.run.until.as_ref().unwrap();
        assert_eq!(until["a_max"], ErrorTarget::Relative(0.02));
        assert_eq!(
            until["mu"],
            ErrorTarget::Bounds {
                rel: None,
                abs: Some(1e-4)
            }
        );
        let s = load_text(
            GOOD,
            &[
                "run.until={ flatness_max = { rel = 0.01, abs = 0.05 } }",
                "run.until_min_time=2",
            ],
        )
        .unwrap();
        let t = s.file().scene.run.until.as_ref().unwrap()["flatness_max"];
        assert_eq!((t.rel(), t.abs()), (Some(0.01), Some(0.05)));
        // Without until nothing of it is written back (summaries unchanged).
        let plain = toml::to_string(load_text(GOOD, &[]).unwrap().file()).unwrap();
        assert!(!plain.contains("until"), "{plain}");
    }

    #[test]
    fn bad_until_is_refused_with_its_key() {
        let key_of = |sets: &[&str]| {
            let e = load_text(GOOD, sets).unwrap_err();
            let m = e.to_string();
            (e.as_input().and_then(|i| i.key.clone()), m)
        };
        let (key, m) = key_of(&["run.until={ f_hfmax = 0.02 }"]);
        assert_eq!(key.as_deref(), Some("run.until.f_hfmax"), "{m}");
        assert!(m.contains("flatness_max") && m.contains("a_max"), "{m}");
        // Not a blocked error: a height's error is its layer quantisation.
        let (key, _) = key_of(&["run.until={ h_amax = 0.02 }"]);
        assert_eq!(key.as_deref(), Some("run.until.h_amax"));
        let (key, m) = key_of(&["run.until={ a_max = 0 }"]);
        assert_eq!(key.as_deref(), Some("run.until.a_max"), "{m}");
        assert!(m.contains("run.until.a_max = 0 is out of range"), "{m}");
        let (key, m) = key_of(&["run.until={ a_max = { abs = -1 } }"]);
        assert_eq!(key.as_deref(), Some("run.until.a_max.abs"), "{m}");
        let (key, m) = key_of(&["run.until={ a_max = { tol = 1 } }"]);
        assert!(m.contains("unknown field `tol`"), "{m}");
        assert!(key.is_some_and(|k| k.starts_with("run.until")), "{m}");
        let (_, m) = key_of(&["run.until={ a_max = {} }"]);
        assert!(m.contains("needs `rel` or `abs`"), "{m}");
        let (key, _) = key_of(&["run.until={}"]);
        assert_eq!(key.as_deref(), Some("run.until"));
        let (key, m) = key_of(&["run.until={ a_max = 0.1 }", "run.until_min_time=11"]);
        assert_eq!(key.as_deref(), Some("run.until_min_time"), "{m}");
        assert!(
            m.contains("is more than the maximum run.production_time = 10"),
            "{m}"
        );
        let (key, _) = key_of(&["run.until_min_collisions_per_particle=5"]);
        assert_eq!(
            key.as_deref(),
            Some("run.until_min_collisions_per_particle")
        );
        // Gravity-free: mu is undefined, so it cannot be asked for.
        let e = load_text(
            &GOOD.replace("lambda = 25", "g = 0"),
            &[
                "box.top={ rule = \"lid\", height = 20 }",
                "run.until={ mu = 0.1 }",
            ],
        )
        .unwrap_err();
        assert_eq!(
            e.as_input().and_then(|i| i.key.as_deref()),
            Some("run.until.mu"),
            "{e}"
        );
    }
}
