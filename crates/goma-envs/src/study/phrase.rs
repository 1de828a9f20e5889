//! The words of a person's chat text, shared by both domains' template translators
//! (`household::phrase`, `overcooked::phrase`): lower-case tokens without punctuation or
//! apostrophes (`don't` is `dont`, `plate(459)` is `plate 459`), words matched in the plural and
//! with one slip of the keyboard, numbers in words, and the cues people use for each kind of
//! message — questions, don't-knows, requests and the social lines that ask for nothing.

/// A text, as tokens.
#[derive(Debug, Clone)]
pub struct Text {
    /// The tokens, in order.
    pub tokens: Vec<String>,
    /// Whether it ends with a question mark.
    pub asks: bool,
}

impl Text {
    /// `text` as tokens.
    pub fn of(text: &str) -> Text {
        let lower = text.to_lowercase().replace(['\u{2019}', '\u{2018}'], "'");
        let spaced: String =
            lower.chars().filter(|&c| c != '\'').map(|c| if c.is_alphanumeric() { c } else { ' ' }).collect();
        let tokens = spaced.split_whitespace().map(str::to_string).collect();
        Text { tokens, asks: lower.trim_end().ends_with('?') }
    }

    /// Where the words of `phrase` (space-separated) stand in a row, exactly.
    pub fn find(&self, phrase: &str) -> Option<usize> {
        let words: Vec<&str> = phrase.split(' ').collect();
        (0..self.tokens.len()).find(|&i| {
            i + words.len() <= self.tokens.len() && words.iter().enumerate().all(|(k, w)| self.tokens[i + k] == *w)
        })
    }

    /// Whether any of `phrases` is in the text.
    pub fn has_any(&self, phrases: &[&str]) -> bool {
        phrases.iter().any(|p| self.find(p).is_some())
    }

    /// Whether every token is one of `words` (phrases count word by word).
    pub fn only(&self, words: &[&str]) -> bool {
        self.tokens.iter().all(|t| words.iter().any(|w| w.split(' ').any(|x| x == t)))
    }
}

/// `word` without a plural ending, when it has one (`forks` → `fork`, `glasses` → `glass`,
/// `knives` → `knife`, `potatoes` → `potato`, `cherries` → `cherry`).
pub fn singular(word: &str) -> Option<String> {
    let rules: [(&str, &str); 6] =
        [("ives", "ife"), ("ies", "y"), ("oes", "o"), ("ses", "s"), ("ches", "ch"), ("shes", "sh")];
    for (end, with) in rules {
        if let Some(stem) = word.strip_suffix(end) {
            if stem.len() >= 2 {
                return Some(format!("{stem}{with}"));
            }
        }
    }
    word.strip_suffix('s').filter(|s| s.len() >= 2 && !s.ends_with('s')).map(str::to_string)
}

/// Whether `token` is `word`: exactly, in the plural, or with one slip (a letter wrong, missing,
/// extra, or two swapped; only for words of five letters or more, and never a token that is a
/// common word of its own, like `place` for `plate`).
pub fn is_word(token: &str, word: &str) -> bool {
    let base = singular(token);
    if token == word || base.as_deref() == Some(word) {
        return true;
    }
    let common = |t: &str| COMMON.contains(&t) || SOCIAL.contains(&t) || FILLER.contains(&t);
    if word.len() < 5 || token.len() < 4 || common(token) || base.as_deref().is_some_and(common) {
        return false;
    }
    if token.bytes().any(|b| b.is_ascii_digit()) {
        return false;
    }
    one_slip(token, word) || base.is_some_and(|s| one_slip(&s, word))
}

/// Whether `a` and `b` differ by one letter changed, added or dropped, or two neighbours swapped.
pub fn one_slip(a: &str, b: &str) -> bool {
    let (a, b): (Vec<char>, Vec<char>) = (a.chars().collect(), b.chars().collect());
    let start = a.iter().zip(&b).take_while(|(x, y)| x == y).count();
    let (ra, rb) = (&a[start..], &b[start..]);
    let end = ra.iter().rev().zip(rb.iter().rev()).take_while(|(x, y)| x == y).count();
    let (ma, mb) = (&ra[..ra.len() - end.min(ra.len())], &rb[..rb.len() - end.min(rb.len())]);
    match (ma.len(), mb.len()) {
        (1, 0 | 1) | (0, 1) => true,
        (2, 2) => ma[0] == mb[1] && ma[1] == mb[0],
        _ => false,
    }
}

/// The number a token says (`2`, `two`, `a couple`: not here, one token only), 0 to 12.
pub fn number(token: &str) -> Option<u32> {
    const WORDS: [&str; 13] =
        ["zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten", "eleven", "twelve"];
    WORDS.iter().position(|w| *w == token).map(|n| n as u32).or_else(|| match token {
        "a" | "an" | "single" => Some(1),
        "both" | "pair" | "couple" => Some(2),
        _ => token.parse().ok().filter(|n| *n <= 12),
    })
}

/// The dish a token numbers (`first`, `2nd`, `second` … ): 1 for the first.
pub fn ordinal(token: &str) -> Option<usize> {
    const WORDS: [&str; 6] = ["first", "second", "third", "fourth", "fifth", "sixth"];
    const SHORT: [&str; 6] = ["1st", "2nd", "3rd", "4th", "5th", "6th"];
    WORDS.iter().position(|w| *w == token).or_else(|| SHORT.iter().position(|w| *w == token)).map(|i| i + 1)
}

/// Lines that ask for nothing: greetings, thanks, agreement. A text of these words only
/// (with [`FILLER`]) is chat with nothing to act on.
pub const SOCIAL: &[&str] = &[
    "hi",
    "hello",
    "hey",
    "heya",
    "hiya",
    "yo",
    "morning",
    "evening",
    "thanks",
    "thank",
    "thx",
    "ty",
    "cheers",
    "ok",
    "okay",
    "k",
    "kk",
    "okey",
    "alright",
    "cool",
    "great",
    "nice",
    "awesome",
    "perfect",
    "good",
    "sure",
    "fine",
    "yes",
    "yeah",
    "yep",
    "yup",
    "no",
    "nope",
    "nah",
    "got it",
    "gotcha",
    "understood",
    "roger",
    "sounds good",
    "no problem",
    "np",
    "bye",
    "goodbye",
    "lol",
    "haha",
    "hmm",
    "wow",
    "sorry",
    "oops",
    "welcome",
    "well done",
    "good job",
    "nice work",
    "great job",
    "amazing",
    "brilliant",
    "excellent",
    "lovely",
    "right",
    "will do",
    "on it",
    "noted",
    "fair enough",
    "appreciate it",
    "appreciated",
    "sweet",
    "hooray",
    "yay",
    "done",
];

/// Words a social line may carry besides [`SOCIAL`]'s.
pub const FILLER: &[&str] = &[
    "there",
    "so",
    "much",
    "very",
    "a",
    "lot",
    "you",
    "the",
    "man",
    "buddy",
    "friend",
    "again",
    "that",
    "this",
    "is",
    "its",
    "it",
    "all",
    "for",
    "me",
    "i",
    "im",
    "we",
    "really",
    "too",
    "just",
    "oh",
    "ah",
    "and",
    "then",
    "ll",
    "do",
    "will",
    "assistant",
    "robot",
    "bot",
    "mate",
    "pal",
    "partner",
    "team",
    "teammate",
    "job",
    "work",
    "thats",
    "sounds",
    "looks",
    "by",
    "way",
    "to",
    "be",
    "am",
    "are",
    "were",
    "was",
    "your",
    "my",
    "of",
    "course",
    "here",
    "now",
    "well",
    "anyway",
    "yet",
    "indeed",
    "totally",
    "sir",
    "guys",
    "everyone",
    "one",
    "bro",
    "dude",
];

/// Whether `text` is only a social line, or begins by thanking for something (`thanks for the
/// help`): chat with nothing to act on.
pub fn is_social(text: &Text) -> bool {
    let core = text.tokens.iter().any(|t| SOCIAL.iter().any(|s| s.split(' ').any(|w| w == t)));
    let thanking = text.tokens.first().is_some_and(|t| t == "thanks" || t == "thank" || t == "ty")
        && text.tokens.iter().any(|t| t == "for");
    let asks_more = text.asks || text.has_any(&["can you", "could you", "would you", "please", "where"]);
    !text.tokens.is_empty() && (core && text.only(&[SOCIAL, FILLER].concat()) || thanking && !asks_more)
}

/// Saying one does not know.
pub const DONT_KNOW: &[&str] = &[
    "dont know",
    "do not know",
    "didnt know",
    "no idea",
    "not sure",
    "unsure",
    "no clue",
    "not a clue",
    "havent seen",
    "have not seen",
    "hadnt seen",
    "didnt see",
    "did not see",
    "cant find",
    "cannot find",
    "can not find",
    "couldnt find",
    "could not find",
    "cant see",
    "cannot see",
    "dunno",
    "idk",
    "beats me",
    "never seen",
    "never saw",
    "not seen",
    "havent found",
    "have not found",
    "no luck",
    "cant remember",
    "dont remember",
    "forgot",
    "not certain",
    "dont see",
    "do not see",
    "cant tell",
    "nowhere",
];

/// Asking where something is, whatever the ending.
pub const QUESTION: &[&str] = &[
    "where",
    "wheres",
    "any idea",
    "which",
    "have you seen",
    "did you see",
    "do you know",
    "you know",
    "seen",
    "spotted",
    "whereabouts",
    "location",
    "locate",
    "tell me where",
    "know where",
    "can you see",
    "do you see",
    "you seen",
    "is there",
    "are there",
    "any sign",
];

/// Asking the other to do something.
pub const REQUEST: &[&str] = &[
    "help",
    "can you",
    "could you",
    "would you",
    "will you",
    "can u",
    "could u",
    "would u",
    "please",
    "pls",
    "plz",
    "i need",
    "we need",
    "need",
    "you do",
    "you take",
    "you handle",
    "you get",
    "you put",
    "you bring",
    "you grab",
    "take care",
    "go get",
    "get",
    "fetch",
    "bring",
    "grab",
    "put",
    "place",
    "set",
    "carry",
    "move",
    "handle",
    "deal with",
    "want you",
    "your job",
    "lets",
    "mind",
    "assist",
    "you can",
    "you could",
    "you should",
    "you go",
    "do the",
    "take the",
    "pick up",
    "collect",
    "gather",
    "give me",
    "hand me",
    "you focus",
];

/// Words that are not slips of a name, though one letter from one (`place`/`plate`).
const COMMON: &[&str] = &[
    "place", "plane", "later", "where", "there", "these", "those", "three", "table", "cable", "state", "plant",
    "while", "white", "which", "could", "would", "should", "think", "thing", "things", "plats", "parts", "party",
    "going", "doing", "being", "start", "stand", "stove", "stave", "store", "shore", "sofas", "forms", "ready",
    "reads", "steal", "steel", "stage", "light", "right", "night", "tight", "shelf", "shell", "spell", "ahead",
    "about", "above", "after", "again", "still", "cooks", "looks", "books", "hooks", "other", "order", "first",
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_match_in_the_plural_and_with_one_slip_only() {
        assert!(is_word("forks", "fork") && is_word("glasses", "glass") && is_word("knives", "knife"));
        assert!(is_word("potatoes", "potato") && is_word("cupcakes", "cupcake"));
        assert!(is_word("fridg", "fridge") && is_word("cuboard", "cupboard") && is_word("tabel", "table"));
        assert!(is_word("pudidng", "pudding") && is_word("salmonn", "salmon"));
        assert!(!is_word("place", "plate") && !is_word("fork", "for") && !is_word("frk", "fork"));
        assert!(!is_word("cupboards", "clipboard") && !is_word("cat", "car"));
        assert_eq!([number("two"), number("3"), number("an"), number("459")], [Some(2), Some(3), Some(1), None]);
    }

    #[test]
    fn social_lines_are_only_social_words() {
        for s in ["Thanks!", "ok", "hi there", "Thank you so much", "thanks for the help", "great job, buddy", "👍 ok"]
        {
            assert!(is_social(&Text::of(s)), "{s}");
        }
        for s in ["the weather is nice today", "ok get the plates", "where is the plate", "hello world"] {
            assert!(!is_social(&Text::of(s)), "{s}");
        }
    }
}
