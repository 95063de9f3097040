//! The documentation stands alone: the README and the sources cite nothing outside the repository,
//! and docs/physics.md, the physics reference they point to, names every key of the rotor file.

use rubsim::config::RotorConfig;

const REPOSITORY: &str = env!("CARGO_MANIFEST_DIR");

fn read(path: &str) -> String {
    std::fs::read_to_string(format!("{REPOSITORY}/{path}")).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Every file below `dir` (relative to the repository) whose name ends in one of `extensions`.
fn files(dir: &str, extensions: &[&str], out: &mut Vec<String>) {
    for entry in std::fs::read_dir(format!("{REPOSITORY}/{dir}")).unwrap() {
        let path = entry.unwrap().path();
        let relative =
            path.strip_prefix(REPOSITORY).unwrap().to_str().unwrap().trim_start_matches('/').to_string();
        if path.is_dir() {
            files(&relative, extensions, out);
        } else if extensions.iter().any(|e| relative.ends_with(e)) {
            out.push(relative);
        }
    }
}

#[test]
fn nothing_points_outside_the_repository() {
    let mut paths = vec!["README.md".to_string(), "rotors/default.toml".to_string()];
    for dir in ["src", "tests", "scripts", "docs", "build"] {
        files(dir, &[".rs", ".py", ".md", ".toml"], &mut paths);
    }
    for path in paths.iter().filter(|p| *p != "tests/documentation.rs") {
        let text = read(path);
        for outside in ["../shared", "design/model.md", "design/fmi.md", "design/topology.md"] {
            assert!(!text.contains(outside), "{path} refers to {outside}, which a clone does not have");
        }
    }
    assert!(read("README.md").contains("(docs/physics.md)"), "the README links the physics reference");
}

#[test]
fn the_physics_reference_names_every_rotor_file_key() {
    let physics = read("docs/physics.md");
    let mut rotor = RotorConfig::default_rotor();
    // The optional keys the default rotor leaves out.
    rotor.rub[0].seal_radius_m = Some(rotor.seal_radius_m(0));
    let mut keys = Vec::new();
    collect(&toml::Value::try_from(&rotor).unwrap(), &mut keys);
    // Every example rotor and every rotor file of the tests (cross-coupled, tabulated, pedestal and
    // inter-shaft bearings, rotor–stator sections, dampers).
    let mut files = Vec::new();
    for dir in ["rotors", "tests/data/topology"] {
        self::files(dir, &[".toml"], &mut files);
    }
    assert!(files.len() >= 8, "{files:?}");
    for path in &files {
        let config = RotorConfig::from_file(std::path::Path::new(&format!("{REPOSITORY}/{path}"))).unwrap();
        collect(&toml::Value::try_from(&config).unwrap(), &mut keys);
    }
    keys.extend(
        ["stiffness_n_m_rad", "damping_n_m_s_rad", "film", "modal_eccentricity_ratio"].map(String::from),
    );
    keys.sort_unstable();
    keys.dedup();
    let named = |k: &String| physics.contains(&format!("`{k}`")) || physics.contains(&format!(".{k}`"));
    let missing: Vec<&String> = keys.iter().filter(|k| !named(k)).collect();
    assert!(missing.is_empty(), "docs/physics.md does not name {missing:?}");
}

/// The leaf key names of a TOML tree.
fn collect(value: &toml::Value, out: &mut Vec<String>) {
    match value {
        toml::Value::Table(table) => {
            for (key, child) in table {
                if child.is_table() || child.is_array() {
                    collect(child, out);
                } else {
                    out.push(key.clone());
                }
            }
        }
        toml::Value::Array(items) => items.iter().for_each(|item| collect(item, out)),
        _ => {}
    }
}
