use super::*;
use crate::project_root;

const FIXTURE_README: &str = "# x\n\n## Results\n\nprose\n\n<!-- results:begin -->\nold\n\
                              <!-- results:end -->\n\nmore prose\n";

fn fixture_records() -> Vec<(String, Record)> {
    vec![("data/results/table1-smoke.json".into(), crate::record::tests::fixture())]
}

/// README.md's section, as committed, must be the rendering of the committed records: this is
/// what keeps README.md's figures from being typed by hand. It fails with no record at all.
#[test]
fn readme_results_are_the_rendering_of_the_committed_records() {
    let root = project_root();
    let text = std::fs::read_to_string(root.join("README.md")).unwrap();
    let expected = rendered_readme(&root, &text).unwrap_or_else(|e| panic!("{e:#}"));
    assert!(expected == text, "{}", difference_hint(&expected, &text));
}

#[test]
fn an_altered_figure_in_a_copy_of_the_readme_is_detected() {
    let root = project_root();
    let text = std::fs::read_to_string(root.join("README.md")).unwrap();
    let (_, section, _) = split(&text).unwrap();
    // The first figure of Table I's first row, one digit up.
    let row = section.find("| Ours |").expect("Table I in the section");
    let digit = row + section[row..].find(|c: char| c.is_ascii_digit()).unwrap();
    let old = section.as_bytes()[digit];
    let new = if old == b'9' { '0' } else { char::from(old + 1) };
    let begin = text.find(BEGIN).unwrap() + BEGIN.len() + 1;
    let mut altered = text.clone();
    altered.replace_range(begin + digit..begin + digit + 1, &new.to_string());
    let expected = rendered_readme(&root, &altered).unwrap();
    assert_ne!(expected, altered);
    assert_eq!(expected, text, "the rendering puts the figure back");
    let hint = difference_hint(&expected, &altered);
    assert!(hint.contains("| Ours |") && hint.contains("cargo xtask readme"), "{hint}");
}

#[test]
fn the_section_is_spliced_between_the_markers_and_an_altered_figure_is_found() {
    let section = render_section(&fixture_records()).unwrap();
    let readme = splice(FIXTURE_README, &section).unwrap();
    assert!(readme.starts_with("# x\n\n## Results\n\nprose\n\n<!-- results:begin -->\n<!--"));
    assert!(readme.ends_with("<!-- results:end -->\n\nmore prose\n"), "{readme}");
    assert!(!readme.contains("\nold\n"));
    assert_eq!(splice(&readme, &section).unwrap(), readme, "splicing again changes nothing");
    // Table I's Ours row on tabletop: 50.0 % beside the paper's 98.8.
    assert!(readme.contains("| 50.0 [98.8] |"), "{readme}");
    let altered = readme.replacen("| 50.0 [98.8] |", "| 50.1 [98.8] |", 1);
    let expected = splice(&altered, &section).unwrap();
    assert_eq!(expected, readme);
    let hint = difference_hint(&expected, &altered);
    let line = readme.lines().position(|l| l.contains("| 50.0 [98.8] |")).unwrap() + 1;
    assert!(hint.contains(&format!("line {line}:")) && hint.contains("50.1 [98.8]"), "{hint}");
}

#[test]
fn a_record_renders_its_heading_tables_outcomes_and_checks() {
    let section = render_section(&fixture_records()).unwrap();
    for part in [
        "### smoke profile, 2026-12-18T10:50:15Z, 2 threads, 0123456: \
         `cargo xtask reproduce-table1 --profile smoke`",
        "Record `data/results/table1-smoke.json`, commit 0123456789abcdef0123456789abcdef01234567.",
        "#### Table I",
        "This run took 2.0 min",
        "| Ours | 66.7 / 0.0 | 66.7 / 0.0 |",
        "| Ours | no-arm-motion 1, time-limit 1 | no-arm-motion 1, time-limit 1 |",
        "The run did not check its plans with the oracle",
        "#### Table II: training time, hours",
        "*derived* at 3200 steps: 0.640",
    ] {
        assert!(section.contains(part), "{part}\n{section}");
    }
    let mut records = fixture_records();
    records[0].1.dirty = None;
    records.push(("data/results/z.json".into(), crate::record::tests::fixture()));
    records[1].1.dirty = Some(true);
    let section = render_section(&records).unwrap();
    let first = section.find("0123456 (the tree's state not recorded):").unwrap();
    let second = section.find("0123456 with uncommitted changes:").unwrap();
    assert!(first < second, "records in the order given: {section}");
}

#[test]
fn no_record_fails_loudly() {
    let err = format!("{:#}", render_section(&[]).unwrap_err());
    assert!(err.contains("no record in data/results"), "{err}");
}

#[test]
fn markers_are_needed_once_each_on_their_own_lines_and_in_order() {
    for (readme, what) in [
        ("no markers\n", "no `<!-- results:begin -->` line"),
        ("<!-- results:begin -->\n", "no `<!-- results:end -->` line"),
        ("<!-- results:end -->\n<!-- results:begin -->\n", "comes before"),
        (
            "<!-- results:begin -->\n<!-- results:begin -->\n<!-- results:end -->\n",
            "more than once",
        ),
        ("x <!-- results:begin -->\n<!-- results:end -->\n", "not on a line of its own"),
    ] {
        let err = format!("{:#}", splice(readme, "s\n").unwrap_err());
        assert!(err.contains(what), "{readme:?}: {err}");
    }
    assert_eq!(
        splice("<!-- results:begin -->\n<!-- results:end -->", "s").unwrap(),
        "<!-- results:begin -->\ns\n<!-- results:end -->"
    );
}
