//! What the fuzz targets share.
#![forbid(unsafe_code)]

/// Loads `data` as a document of `format` into a fresh agent: the load either succeeds or
/// fails with an error that leaves the agent as it was; never a panic, an overflow or
/// unbounded memory.
pub fn load_changes_all_or_nothing(data: &[u8], format: &str, name: &str) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let world = kbreg_core::World::new();
    let agent = world
        .create_agent("a")
        .expect("a fresh world takes an agent");
    let before = agent.version();
    if agent.load_text(text, format, name).is_err() {
        assert_eq!(agent.version(), before, "a failed load changes nothing");
    }
}

/// Flags waiting to be cancelled, each with its time.
static PENDING: std::sync::Mutex<Vec<(std::time::Instant, kbreg_core::Cancel)>> =
    std::sync::Mutex::new(Vec::new());

/// A flag that cancels itself after `ms` milliseconds (the fuzzer must not hang on a slow
/// request). One watchdog thread serves the whole run: a thread per input, still sleeping
/// when libFuzzer exits, is what LeakSanitizer reports at exit as a leak (and libFuzzer then
/// saves an empty input as the "crash").
pub fn cancel_after(ms: u64) -> kbreg_core::Cancel {
    static THREAD: std::sync::Once = std::sync::Once::new();
    THREAD.call_once(|| {
        std::thread::spawn(|| {
            loop {
                std::thread::sleep(std::time::Duration::from_millis(20));
                let now = std::time::Instant::now();
                let mut pending = PENDING.lock().unwrap_or_else(|e| e.into_inner());
                pending.retain(|(due, c)| {
                    if *due <= now {
                        c.cancel();
                    }
                    *due > now
                });
            }
        });
    });
    let c = kbreg_core::Cancel::new();
    PENDING.lock().unwrap_or_else(|e| e.into_inner()).push((
        std::time::Instant::now() + std::time::Duration::from_millis(ms),
        c.clone(),
    ));
    c
}

/// Reads `data` as RDF/XML twice, with kbreg's reader (the dialect pre-pass, then oxrdfxml in
/// lenient mode) and with plain oxrdfxml in strict mode. On a standard document that plain
/// oxrdfxml reads and kbreg does not refuse, both must give the same statements (blank nodes
/// compared as `_`). Documents with what the pre-pass changes on purpose (comments and CDATA
/// inside literals, a second `xml:base`, empty `xml:lang`, other parse types, Ontologenius'
/// probability) are not compared.
pub fn rdfxml_agrees_with_oxrdfxml(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let changed = ["<!--", "<![CDATA[", "lang=\"\"", "lang=''", "ontologenius"];
    let nested_base = text.matches("xml:base").count() > 1;
    if changed.iter().any(|c| text.contains(c)) || nested_base || !standard_parse_types(text) {
        return;
    }
    let Ok(reference) = oxrdfxml::RdfXmlParser::new()
        .for_slice(text.as_bytes())
        .collect::<Result<Vec<_>, _>>()
    else {
        return;
    };
    // kbreg checks more than oxrdfxml (well-formedness, forbidden attribute combinations,
    // bounds): a document it refuses is compared by the real-ontology tests, not here
    let Ok(mine) = kbreg_core::load::parse_text(text, "owl").map(|p| p.triples) else {
        return;
    };
    let mut mine: Vec<String> = mine
        .iter()
        .map(|t| {
            let (s, o) = (raw_term(&t.subject), raw_term(&t.object));
            format!("{s} <{}> {o}", t.predicate)
        })
        .collect();
    let mut theirs: Vec<String> = reference
        .iter()
        .map(|t| {
            let s = match &t.subject {
                oxrdf::NamedOrBlankNode::NamedNode(n) => format!("<{}>", n.as_str()),
                oxrdf::NamedOrBlankNode::BlankNode(_) => "_".to_owned(),
            };
            let o = match &t.object {
                oxrdf::Term::NamedNode(n) => format!("<{}>", n.as_str()),
                oxrdf::Term::Literal(l) => {
                    literal(l.value(), Some(l.datatype().as_str()), l.language())
                }
                _ => "_".to_owned(),
            };
            format!("{s} <{}> {o}", t.predicate.as_str())
        })
        .collect();
    mine.sort_unstable();
    theirs.sort_unstable();
    assert_eq!(mine, theirs, "kbreg and oxrdfxml read different statements");
}

/// Every `parseType` in `text` is one of the three RDF/XML defines.
fn standard_parse_types(text: &str) -> bool {
    text.match_indices("parseType=").all(|(at, key)| {
        let value = &text[at + key.len()..];
        ["Resource", "Collection", "Literal"]
            .iter()
            .any(|v| {
                let quote = value.get(..1).unwrap_or("");
                value.get(1..).is_some_and(|rest| rest.starts_with(&format!("{v}{quote}")))
            })
    })
}

/// A term of kbreg's raw triples as text: `<iri>`, `_` or a literal.
fn raw_term(term: &kbreg_core::load::RawTerm) -> String {
    use kbreg_core::load::RawTerm;
    match term {
        RawTerm::Iri(iri) => format!("<{iri}>"),
        RawTerm::Blank(_) => "_".to_owned(),
        RawTerm::Literal {
            value,
            datatype,
            lang,
        } => literal(value, datatype.as_deref(), lang.as_deref()),
    }
}

/// A literal as text, a simple literal's `xsd:string` and a tagged one's `rdf:langString`
/// left unsaid.
fn literal(value: &str, datatype: Option<&str>, lang: Option<&str>) -> String {
    const IMPLIED: [&str; 2] = [
        "http://www.w3.org/2001/XMLSchema#string",
        "http://www.w3.org/1999/02/22-rdf-syntax-ns#langString",
    ];
    const XML_LITERAL: &str = "http://www.w3.org/1999/02/22-rdf-syntax-ns#XMLLiteral";
    // kbreg normalises line ends, and white space in attribute values, as XML says; oxrdfxml
    // does neither
    let value = value.replace("\r\n", "\n").replace(['\n', '\t', '\r'], " ");
    match (lang, datatype) {
        // the namespaces in scope are written into an XML literal's text, and kbreg declares
        // a dialect's undeclared prefixes on the root: the text is not compared
        (_, Some(XML_LITERAL)) => "an XML literal".to_owned(),
        (Some(lang), _) => format!("{value:?}@{lang}"),
        (None, Some(dt)) if !IMPLIED.contains(&dt) => format!("{value:?}^^<{dt}>"),
        _ => format!("{value:?}"),
    }
}
