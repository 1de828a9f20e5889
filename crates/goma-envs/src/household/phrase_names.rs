//! What people call VirtualHome's classes: the everyday names of every object and place of the
//! built-in apartments and the Watch-And-Help episodes (`cutleryfork` is a fork, `kitchencabinet`
//! a cupboard or a cabinet), one or more words each. A name may fit several classes (`glass`:
//! `wineglass` and `waterglass`; `cabinet`); `household::phrase` chooses among them. The class's own
//! name is always one of its names.

/// The everyday names of each class (the class's own name is added by [`names_of`]).
const NAMES: &[(&str, &[&str])] = &[
    // Tableware and kitchen things.
    ("cutleryfork", &["fork", "cutlery fork", "dinner fork", "table fork", "cutlery", "silverware"]),
    (
        "cutleryknife",
        &["knife", "cutlery knife", "table knife", "butter knife", "dinner knife", "cutlery", "silverware"],
    ),
    ("wineglass", &["wine glass", "glass", "stemglass", "goblet", "wine cup"]),
    ("waterglass", &["water glass", "glass", "tumbler", "drinking glass", "cup"]),
    ("plate", &["dish", "dinner plate", "plates"]),
    ("dishbowl", &["bowl", "dish bowl", "soup bowl", "cereal bowl"]),
    ("mug", &["cup", "coffee cup", "coffee mug", "tea cup", "teacup"]),
    ("cookingpot", &["pot", "cooking pot", "saucepan", "pan"]),
    ("fryingpan", &["frying pan", "pan", "skillet", "frypan"]),
    ("cuttingboard", &["cutting board", "chopping board", "board"]),
    ("coffeepot", &["coffee pot", "coffeepot", "carafe", "kettle"]),
    ("oventray", &["oven tray", "baking tray", "tray", "baking sheet"]),
    ("dishwashingliquid", &["dish soap", "washing up liquid", "dishwashing liquid", "detergent"]),
    ("washingsponge", &["sponge", "washing sponge", "scrubber"]),
    ("condimentbottle", &["condiment bottle", "condiment", "sauce", "ketchup", "sauce bottle"]),
    ("condimentshaker", &["salt shaker", "pepper shaker", "shaker", "salt", "pepper"]),
    // Food.
    ("salmon", &["fish", "salmon fillet"]),
    ("apple", &["apple"]),
    ("pudding", &["pudding", "dessert", "custard"]),
    ("cupcake", &["cupcake", "cup cake", "muffin", "cake"]),
    ("poundcake", &["pound cake", "cake", "loaf cake"]),
    ("bananas", &["banana", "bananas"]),
    ("bellpepper", &["bell pepper", "pepper", "capsicum"]),
    ("breadslice", &["bread", "slice of bread", "bread slice", "toast"]),
    ("candybar", &["candy bar", "candy", "chocolate bar", "chocolate", "snack bar"]),
    ("carrot", &["carrot"]),
    ("cereal", &["cereal", "cereal box", "cornflakes"]),
    ("chicken", &["chicken"]),
    ("chinesefood", &["chinese food", "takeout", "take out", "chinese takeaway", "takeaway"]),
    ("chips", &["chips", "crisps", "potato chips", "bag of chips"]),
    ("chocolatesyrup", &["chocolate syrup", "syrup", "chocolate sauce"]),
    ("crackers", &["cracker", "crackers"]),
    ("creamybuns", &["creamy buns", "cream buns", "buns", "bun"]),
    ("cutlets", &["cutlet", "cutlets", "meat"]),
    ("juice", &["juice", "orange juice", "juice bottle"]),
    ("lime", &["lime"]),
    ("milk", &["milk", "milk carton", "carton of milk"]),
    ("mincedmeat", &["minced meat", "mince", "ground beef", "ground meat", "meat"]),
    ("peach", &["peach"]),
    ("pie", &["pie"]),
    ("plum", &["plum"]),
    ("salad", &["salad"]),
    ("whippedcream", &["whipped cream", "cream", "squirty cream"]),
    // Other things one can carry.
    ("barsoap", &["soap", "bar of soap", "soap bar"]),
    ("book", &["book", "novel"]),
    ("box", &["box", "cardboard box"]),
    ("bucket", &["bucket", "pail"]),
    ("candle", &["candle"]),
    ("cellphone", &["phone", "cell phone", "mobile", "mobile phone", "smartphone"]),
    ("chair", &["chair", "seat"]),
    ("clock", &["clock", "alarm clock"]),
    ("clothespants", &["pants", "trousers", "jeans"]),
    ("clothespile", &["clothes", "pile of clothes", "laundry", "clothes pile"]),
    ("clothesshirt", &["shirt", "t shirt", "tshirt", "top"]),
    ("coatrack", &["coat rack", "coat stand"]),
    ("deodorant", &["deodorant"]),
    ("facecream", &["face cream", "moisturizer", "moisturiser", "lotion"]),
    ("folder", &["folder", "file"]),
    ("glasses", &["glasses", "eyeglasses", "spectacles", "reading glasses", "specs"]),
    ("globe", &["globe"]),
    ("hairproduct", &["hair product", "hair gel", "shampoo", "hairspray", "hair spray"]),
    ("hanger", &["hanger", "coat hanger", "clothes hanger"]),
    ("keyboard", &["keyboard"]),
    ("lotionbottle", &["lotion bottle", "lotion", "body lotion"]),
    ("magazine", &["magazine", "mag"]),
    ("mouse", &["mouse", "computer mouse"]),
    ("notes", &["notes", "notebook", "note", "notepad"]),
    ("painkillers", &["painkillers", "pills", "medicine", "aspirin", "tablets"]),
    ("paper", &["paper", "sheet of paper", "papers"]),
    ("perfume", &["perfume", "cologne"]),
    ("pillow", &["pillow", "cushion"]),
    ("radio", &["radio"]),
    ("remotecontrol", &["remote", "remote control", "tv remote", "controller", "clicker"]),
    ("rug", &["rug", "carpet", "mat"]),
    ("slippers", &["slippers", "slipper"]),
    ("teddybear", &["teddy", "teddy bear", "bear", "stuffed animal"]),
    ("toiletpaper", &["toilet paper", "toilet roll", "loo roll", "tissue"]),
    ("toothbrush", &["toothbrush", "tooth brush"]),
    ("toothpaste", &["toothpaste", "tooth paste"]),
    ("towel", &["towel", "hand towel", "bath towel"]),
    ("toy", &["toy"]),
    ("wallphone", &["wall phone", "telephone", "landline"]),
    ("wallpictureframe", &["picture", "picture frame", "painting", "frame"]),
    ("photoframe", &["photo frame", "photo", "picture frame", "frame"]),
    // Places: furniture and appliances.
    ("kitchentable", &["kitchen table", "table", "dining table", "dinner table"]),
    ("coffeetable", &["coffee table", "table", "low table", "living room table"]),
    ("desk", &["desk", "table", "work desk", "writing desk"]),
    ("kitchencabinet", &["kitchen cabinet", "cabinet", "cupboard", "kitchen cupboard", "cabinets", "cupboards"]),
    ("cabinet", &["cabinet", "cupboard"]),
    ("bathroomcabinet", &["bathroom cabinet", "cabinet", "medicine cabinet", "bathroom cupboard", "cupboard"]),
    ("kitchencounter", &["kitchen counter", "counter", "countertop", "worktop", "counter top", "kitchen top"]),
    ("bathroomcounter", &["bathroom counter", "counter", "vanity", "sink counter"]),
    ("kitchencounterdrawer", &["drawer", "kitchen drawer", "counter drawer", "cutlery drawer", "drawers"]),
    ("closetdrawer", &["drawer", "closet drawer", "dresser", "chest of drawers"]),
    ("fridge", &["fridge", "refrigerator", "refridgerator", "frige", "icebox", "freezer"]),
    ("dishwasher", &["dishwasher", "dish washer"]),
    ("microwave", &["microwave", "microwave oven"]),
    ("stove", &["stove", "oven", "cooker", "hob", "range"]),
    ("stovefan", &["stove fan", "extractor", "hood", "extractor fan"]),
    ("toaster", &["toaster"]),
    ("coffeemaker", &["coffee maker", "coffee machine", "espresso machine"]),
    ("sink", &["sink", "basin"]),
    ("faucet", &["faucet", "tap"]),
    ("garbagecan", &["garbage can", "bin", "trash", "trash can", "rubbish bin", "waste bin", "garbage"]),
    ("bookshelf", &["bookshelf", "book shelf", "bookcase", "shelf", "shelves"]),
    ("shelf", &["shelf", "shelves"]),
    ("wallshelf", &["wall shelf", "shelf", "shelves"]),
    ("nightstand", &["nightstand", "night stand", "bedside table", "side table"]),
    ("tvstand", &["tv stand", "tv table", "tv cabinet", "media stand"]),
    ("sofa", &["sofa", "couch", "settee"]),
    ("bed", &["bed"]),
    ("bench", &["bench"]),
    ("closet", &["closet", "wardrobe"]),
    ("bathtub", &["bathtub", "bath", "tub", "bath tub"]),
    ("toilet", &["toilet", "loo", "wc"]),
    ("towelrack", &["towel rack", "towel rail", "rack"]),
    ("washingmachine", &["washing machine", "washer", "laundry machine"]),
    ("printer", &["printer"]),
    ("mousemat", &["mouse mat", "mouse pad", "mousepad"]),
    ("computer", &["computer", "pc", "laptop"]),
    ("cpuscreen", &["screen", "monitor", "computer screen"]),
    ("tv", &["tv", "television", "telly"]),
    ("knifeblock", &["knife block", "knife holder"]),
    ("papertray", &["paper tray", "in tray", "letter tray"]),
    ("stall", &["stall", "shower stall", "shower"]),
    ("standingmirror", &["mirror", "standing mirror"]),
    ("tablelamp", &["table lamp", "lamp"]),
    ("ceilinglamp", &["ceiling lamp", "ceiling light", "light"]),
    ("walllamp", &["wall lamp", "wall light"]),
    ("lightswitch", &["light switch", "switch"]),
    ("powersocket", &["socket", "power socket", "outlet", "plug"]),
    ("orchid", &["orchid", "flower", "flowers"]),
    ("plant", &["plant", "houseplant", "pot plant"]),
    ("vase", &["vase"]),
    ("curtains", &["curtains", "curtain", "drapes", "blinds"]),
    ("window", &["window"]),
    ("door", &["door"]),
    ("doorjamb", &["doorway", "door frame"]),
    ("floor", &["floor", "ground"]),
    ("character", &["person", "character"]),
    ("wall", &["wall"]),
    ("ceiling", &["ceiling"]),
    // Rooms.
    ("kitchen", &["kitchen"]),
    ("livingroom", &["living room", "lounge", "sitting room", "front room", "family room", "livingroom"]),
    ("bedroom", &["bedroom", "bed room"]),
    ("bathroom", &["bathroom", "bath room", "restroom", "washroom"]),
    ("diningroom", &["dining room"]),
];

/// The everyday names of `class`, its own name first (an unknown class has only its own).
pub fn names_of(class: &str) -> Vec<&str> {
    let mut out = vec![class];
    if let Some((_, names)) = NAMES.iter().find(|(c, _)| *c == class) {
        out.extend(names.iter().copied().filter(|n| *n != class));
    }
    out
}

/// Whether `class` has everyday names of its own.
pub fn is_named(class: &str) -> bool {
    NAMES.iter().any(|(c, _)| *c == class)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::household::builtin::builtin_episodes;

    #[test]
    fn every_class_of_the_built_in_apartments_has_everyday_names() {
        let mut missing: Vec<String> = builtin_episodes()
            .expect("built-in")
            .iter()
            .flat_map(|e| e.graph.nodes().iter().map(|n| n.class_name.clone()).collect::<Vec<_>>())
            .filter(|c| !is_named(c))
            .collect();
        missing.sort();
        missing.dedup();
        assert!(missing.is_empty(), "no everyday names for {missing:?}");
    }

    #[test]
    fn every_class_of_the_watch_and_help_episodes_has_everyday_names() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/virtualhome/episodes");
        if !dir.is_dir() {
            eprintln!("skipped: no Watch-And-Help episodes at {}", dir.display());
            return;
        }
        let mut missing = Vec::new();
        let episodes = crate::household::episode::load_episodes(&dir).expect("the WAH episodes");
        for n in episodes.iter().flat_map(|e| e.graph.nodes().to_vec()) {
            if !is_named(&n.class_name) && !missing.contains(&n.class_name) {
                missing.push(n.class_name.clone());
            }
        }
        assert!(missing.is_empty(), "no everyday names for {missing:?}");
    }
}
