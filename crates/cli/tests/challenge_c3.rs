//! The planning challenge C3 (issue 13): the closed tour computed on a map as `planning.out`
//! computes it ([`ciberpath_agent::tour`], `protocol.md` §4.4), checked on the official C3 and
//! C4 labs' true walls against the simulator's golden `planning.out` files and scored 1 by the
//! `planning_score.awk` replica (§4.7).
use ciberpath_agent::known_map::from_lab;
use ciberpath_agent::map::Cell;
use ciberpath_agent::plan::UnknownAs;
use ciberpath_agent::tour::shortest_tour;
use ciberpath_proto::{Compat, Lab, LabCell};
use ciberpath_sim::grading::planning_score_at;

/// The official lab `stem`'s true walls seen from its start (3, 11), and its targets' cells
/// relative to the start, by id.
fn true_map(stem: &str) -> (ciberpath_agent::map::GridMap, Vec<Cell>) {
    let name = format!("labs/rmi-2122/{stem}-lab.xml");
    let lab = Lab::parse(&ciberpath_testdata::text(&name), &name).expect("parses");
    let start = LabCell::new(5, 1);
    let targets = lab
        .targets
        .iter()
        .map(|t| Cell::relative(Lab::cell_of(t.position), start))
        .collect();
    (from_lab(&lab, start, None), targets)
}

#[test]
fn the_tour_on_the_true_walls_is_the_golden_planning_outs_and_its_path_scores_1() {
    for (stem, line, length) in [("C3", " 0 1 2 0", 76), ("C4", " 0 1 3 2 0", 116)] {
        let golden = ciberpath_testdata::text(&format!("golden/sim-outputs/{stem}-planning.out"));
        let lines: Vec<&str> = golden.lines().collect();
        assert_eq!((lines[27], lines[28]), (line, &*format!("{length}.000000")));
        let (map, targets) = true_map(stem);
        assert_eq!(targets[0], Cell::START, "{stem}: target 0 at the start");
        for unknown in [UnknownAs::Open, UnknownAs::Closed] {
            let tour = shortest_tour(&map, &targets, unknown).expect("a tour");
            let order: String = tour.order.iter().map(|id| format!(" {id}")).collect();
            assert_eq!((order.as_str(), tour.length), (line, length), "{stem}");
            assert_eq!(tour.cells.len(), length / 2 + 1);
            let text = tour.path_text();
            let score = planning_score_at(Compat::V2026, &golden, &text);
            assert_eq!(score.score, 1.0, "{stem}: {score:?}\n{text}");
            assert!(
                !text.contains("\n\n") && text.starts_with("0 0\n") && text.ends_with("\n0 0\n")
            );
        }
    }
}
