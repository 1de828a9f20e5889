//! The `oracle` reference speaker: what telling locations can buy at best.
//!
//! It is not a method a real assistant could run: it reads the simulated human's goal, belief and
//! committed guesses. Each step it tells the human the location of one object the human lacks
//! for its current task and would not find at its first guess, if the assistant knows one and it
//! is hidden in a closed container (what lies on a surface the human sees on entering the room;
//! telling it costs a message for little). Its steps and cost show what a speaker of
//! `share_info` messages can reach on a scenario set.
//!
//! Under the complementary condition the human knows where the assistant's objects are, and the
//! oracle's assistant is told that at the start, for free
//! ([`Helper::told_what_the_human_knows_of_its_part`]): its cost then bounds what shares and
//! answers to requests can buy alike.
//!
//! [`Helper::told_what_the_human_knows_of_its_part`]: super::assistant::Helper::told_what_the_human_knows_of_its_part

use super::agents::SimHuman;
use super::graph::SceneGraph;
use super::layout::{Layout, PlaceKind};
use super::message::share_message;
use super::message::Message;
use goma_core::Belief;

/// The oracle's message this step: `(object index, share_info)`, or None when the human lacks
/// nothing the assistant (belief `assistant`, knowledge below `h_max`) could tell. `told` marks
/// objects already talked about.
pub(crate) fn oracle_share(
    layout: &Layout,
    graph: &SceneGraph,
    human: &SimHuman,
    assistant: &Belief,
    told: &[bool],
    h_max: f64,
) -> Option<(usize, Message)> {
    let n = layout.objects.len();
    let human_knows = |i: usize| human.body.belief.knows(i, h_max);
    for group in human.task_groups() {
        let tasks = human.body.tasks(layout, graph, &group);
        if tasks.iter().all(|t| t.need == 0) {
            continue;
        }
        for task in tasks.iter().filter(|t| t.need > 0) {
            let target = layout.place_of_node(task.predicate.target);
            let usable = |i: usize, v: usize| {
                layout.object_class[i] == task.predicate.class && Some(v) != target && layout.holder_seat(v).is_none()
            };
            let truth = |i: usize| layout.locate(graph, layout.objects[i]);
            // Objects the human will use without help: known ones, and unknown ones its first
            // guess already puts in the right place.
            let known = (0..n).filter(|&i| human_knows(i) && usable(i, human.body.belief.belief.factor(i).argmax()));
            let lucky = (0..n)
                .filter(|&i| !human_knows(i) && truth(i).is_some_and(|v| usable(i, v) && human.body.sample[i] == v));
            if (known.count() + lucky.count()) as u32 >= task.need {
                continue;
            }
            let tellable = (0..n).find(|&i| {
                !told[i]
                    && !human_knows(i)
                    && assistant.entropy(i) < h_max
                    && truth(i).is_some_and(|v| {
                        usable(i, v)
                            && assistant.factor(i).argmax() == v
                            && layout.places[v].kind == PlaceKind::Openable
                    })
            });
            if let Some(i) = tellable {
                let m = share_message(layout, graph, layout.objects[i], assistant.factor(i).argmax())?;
                return Some((i, m));
            }
        }
        return None; // only the group the human works on now
    }
    None
}
