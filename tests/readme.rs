//! README.md stays true: its quick start is exactly two commands, one that runs refshade and
//! one that runs the tests, and its custom-shader example is the example's own code.

#[test]
fn readme_quick_start_is_two_commands() {
    let readme = include_str!("../README.md");
    let section = readme
        .split("## Quick start")
        .nth(1)
        .expect("a Quick start section");
    let block = section
        .split("```sh\n")
        .nth(1)
        .and_then(|b| b.split("```").next())
        .expect("a sh block");
    let commands: Vec<&str> = block.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(
        commands,
        ["cargo run --release -- eval d_ggx 0.5 0.25", "cargo test"]
    );
}

#[test]
fn readme_shows_the_examples_own_code() {
    let readme = include_str!("../README.md");
    for example in [
        include_str!("../examples/check_my_shader.rs"),
        include_str!("../examples/prove_my_brdf.rs"),
    ] {
        assert_example_in(readme, example);
    }
}

/// The lines of `example` between its README markers appear in `readme`, unindented once.
fn assert_example_in(readme: &str, example: &str) {
    let start =
        example.find("// README:start\n").expect("start marker") + "// README:start\n".len();
    let end = example.find("    // README:end").expect("end marker");
    let body: Vec<&str> = example[start..end]
        .lines()
        .map(|l| l.strip_prefix("    ").unwrap_or(l))
        .collect();
    assert!(
        readme.contains(&body.join("\n")),
        "README.md's copy of an example differs from examples/: {}",
        body.join("\n")
    );
}

#[test]
fn docs_limits_holds_every_limit_as_declared() {
    let doc = include_str!("../docs/limits.md");
    let table = refshade::limits::markdown_table();
    assert!(
        doc.contains(&table),
        "docs/limits.md's table differs from refshade::limits; it should read:\n{table}"
    );
}
