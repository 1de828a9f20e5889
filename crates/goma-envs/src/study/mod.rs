//! The human study's pieces in the library: a trial played by a person in the human's seat
//! ([`live`]), the words of a person's chat shared by both domains' template translators
//! ([`phrase`]), and the Likert ratings of each trial ([`ratings`]). The study's server, its
//! database and its pages are in goma-cli (`goma serve`).

pub mod live;
pub mod phrase;
pub mod ratings;
