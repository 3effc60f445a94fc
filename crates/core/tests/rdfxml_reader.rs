//! The RDF/XML reader (the dialect pre-pass and oxrdfxml), statement by statement: RDF/XML's
//! constructs, the Ontologenius dialect, entities, lines, errors, and every corpus file.

use kbreg_core::load::{ParseError, RawTerm, RawTriple, parse_text};

const RDF_NS: &str = "http://www.w3.org/1999/02/22-rdf-syntax-ns#";
const RDF_TYPE: &str = "http://www.w3.org/1999/02/22-rdf-syntax-ns#type";
const RDF_FIRST: &str = "http://www.w3.org/1999/02/22-rdf-syntax-ns#first";

/// Reads RDF/XML text.
fn parse(text: &str) -> Result<Vec<RawTriple>, ParseError> {
    parse_text(text, "owl").map(|p| p.triples)
}

/// Well-known namespaces, abbreviated in rendered triples.
const PREFIXES: [(&str, &str); 4] = [
    (RDF_NS, "rdf:"),
    ("http://www.w3.org/2000/01/rdf-schema#", "rdfs:"),
    ("http://www.w3.org/2002/07/owl#", "owl:"),
    ("http://www.w3.org/2001/XMLSchema#", "xsd:"),
];

/// Standard declarations for the inline documents.
const HEAD: &str = r#"xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#" xmlns:rdfs="http://www.w3.org/2000/01/rdf-schema#" xmlns:owl="http://www.w3.org/2002/07/owl#" xmlns:ex="http://ex.org/""#;

fn short(iri: &str) -> String {
    for (ns, prefix) in PREFIXES {
        if let Some(local) = iri.strip_prefix(ns) {
            return format!("{prefix}{local}");
        }
    }
    iri.to_owned()
}

fn term(t: &RawTerm) -> String {
    match t {
        RawTerm::Iri(iri) => format!("<{}>", short(iri)),
        RawTerm::Blank(label) => format!("_:{label}"),
        RawTerm::Literal {
            value,
            datatype: Some(datatype),
            ..
        } => format!("{value:?}^^<{}>", short(datatype)),
        RawTerm::Literal {
            value,
            lang: Some(lang),
            ..
        } => format!("{value:?}@{lang}"),
        RawTerm::Literal { value, .. } => format!("{value:?}"),
    }
}

/// Renders triples as `line <s> <p> <o>`.
fn render(triples: &[RawTriple]) -> Vec<String> {
    triples
        .iter()
        .map(|t| {
            let (s, p, o) = (term(&t.subject), short(&t.predicate), term(&t.object));
            format!("{} {s} <{p}> {o}", t.line)
        })
        .collect()
}

/// Parses `text`, which must succeed, and renders its triples.
fn triples(text: &str) -> Rendered {
    match parse(text) {
        Ok(triples) => Rendered(render(&triples)),
        Err(e) => panic!("parse failed at line {}: {}", e.line, e.message),
    }
}

/// Rendered triples, equal to a list that holds the same ones in any order: the reader
/// promises no order (it gives oxrdfxml's).
#[derive(Debug)]
struct Rendered(Vec<String>);

impl std::ops::Deref for Rendered {
    type Target = Vec<String>;
    fn deref(&self) -> &Vec<String> {
        &self.0
    }
}

impl<T: AsRef<str>, const N: usize> PartialEq<[T; N]> for Rendered {
    fn eq(&self, other: &[T; N]) -> bool {
        let mut mine: Vec<&str> = self.0.iter().map(String::as_str).collect();
        let mut theirs: Vec<&str> = other.iter().map(AsRef::as_ref).collect();
        mine.sort_unstable();
        theirs.sort_unstable();
        mine == theirs
    }
}

/// Wraps `body` in an `rdf:RDF` element with [`HEAD`] and `extra` declarations.
fn doc(extra: &str, body: &str) -> String {
    format!("<rdf:RDF {HEAD} {extra}>\n{body}\n</rdf:RDF>")
}

/// Reads `body` in an `rdf:RDF` element with `extra` declarations, which must succeed, and
/// renders its triples.
fn reads(extra: &str, body: &str) -> Rendered {
    triples(&doc(extra, body))
}

/// Parses `text`, which must fail, and returns the error.
fn failure(text: &str) -> ParseError {
    match parse(text) {
        Ok(triples) => panic!("expected an error, got {:?}", render(&triples)),
        Err(e) => e,
    }
}

#[test]
fn description_typed_nodes_resources_and_literals() {
    let text = doc(
        "",
        r#"<rdf:Description rdf:about="http://ex.org/a">
  <ex:knows rdf:resource="http://ex.org/b"/>
  <rdfs:label xml:lang="EN-gb">A</rdfs:label>
  <ex:age rdf:datatype="http://www.w3.org/2001/XMLSchema#int">42</ex:age>
  <ex:note>plain</ex:note>
</rdf:Description>
<owl:Class rdf:about="http://ex.org/C"/>
<owl:NamedIndividual rdf:about="http://ex.org/i">
  <rdf:type rdf:resource="http://ex.org/C"/>
</owl:NamedIndividual>"#,
    );
    assert_eq!(
        triples(&text),
        [
            "3 <http://ex.org/a> <http://ex.org/knows> <http://ex.org/b>",
            "4 <http://ex.org/a> <rdfs:label> \"A\"@en-gb",
            "5 <http://ex.org/a> <http://ex.org/age> \"42\"^^<xsd:int>",
            "6 <http://ex.org/a> <http://ex.org/note> \"plain\"",
            "8 <http://ex.org/C> <rdf:type> <owl:Class>",
            "9 <http://ex.org/i> <rdf:type> <owl:NamedIndividual>",
            "10 <http://ex.org/i> <rdf:type> <http://ex.org/C>",
        ]
    );
}

#[test]
fn rdf_id_and_absolute_base_resolution() {
    let text = doc(
        r#"xml:base="http://ex.org/dir/onto""#,
        r##"<rdf:Description rdf:ID="x">
  <ex:p rdf:resource="#y"/>
  <ex:p rdf:resource="other#z"/>
  <ex:p rdf:resource="../up"/>
  <ex:p rdf:resource="/root"/>
  <ex:p rdf:resource=""/>
  <ex:p rdf:resource="urn:isbn:1"/>
</rdf:Description>
<rdf:Description rdf:about="sub/" xml:base="http://ex.org/other/">
  <ex:p rdf:resource="./q"/>
</rdf:Description>"##,
    );
    let x = "<http://ex.org/dir/onto#x> <http://ex.org/p>";
    assert_eq!(
        triples(&text),
        [
            format!("3 {x} <http://ex.org/dir/onto#y>"),
            format!("4 {x} <http://ex.org/dir/other#z>"),
            format!("5 {x} <http://ex.org/up>"),
            format!("6 {x} <http://ex.org/root>"),
            format!("7 {x} <http://ex.org/dir/onto>"),
            format!("8 {x} <urn:isbn:1>"),
            "11 <http://ex.org/other/sub/> <http://ex.org/p> <http://ex.org/other/q>".to_owned(),
        ]
    );
}

#[test]
fn relative_base_policy() {
    let text = r##"<rdf:RDF xmlns="bedroom#" xml:base="bedroom"
     xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#"
     xmlns:owl="http://www.w3.org/2002/07/owl#">
  <owl:Ontology rdf:about="bedroom"/>
  <owl:NamedIndividual rdf:about="bedroom#room_B_table_0">
    <isOn rdf:resource="expe_ontologies#32"/>
    <isOn rdf:resource="#local"/>
    <isOn rdf:resource="table_O_1"/>
    <isOn rdf:resource=""/>
  </owl:NamedIndividual>
  <rdf:Description rdf:ID="viaId"/>
</rdf:RDF>"##;
    assert_eq!(
        triples(text),
        [
            "4 <bedroom> <rdf:type> <owl:Ontology>",
            "5 <bedroom#room_B_table_0> <rdf:type> <owl:NamedIndividual>",
            "6 <bedroom#room_B_table_0> <bedroom#isOn> <expe_ontologies#32>",
            "7 <bedroom#room_B_table_0> <bedroom#isOn> <bedroom#local>",
            "8 <bedroom#room_B_table_0> <bedroom#isOn> <table_O_1>",
            "9 <bedroom#room_B_table_0> <bedroom#isOn> <bedroom>",
        ]
    );
    // `rdf:Description rdf:ID` yields no triple by itself; check the IRI separately.
    let with_label = text.replace(
        r#"rdf:ID="viaId"/>"#,
        r##"rdf:ID="viaId"><isOn rdf:resource="#q"/></rdf:Description>"##,
    );
    let all = triples(&with_label);
    assert_eq!(all[6], "11 <bedroom#viaId> <bedroom#isOn> <bedroom#q>");
    // No base at all: fragments and ids stay bare.
    let bare = r##"<rdf:RDF xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#">
<rdf:Description rdf:ID="a"><rdf:value rdf:resource="#b"/></rdf:Description></rdf:RDF>"##;
    assert_eq!(triples(bare), ["2 <#a> <rdf:value> <#b>"]);
}

/// The objects of `rdf:resource` references, each on its own property element, under `base`
/// (none: no `xml:base`).
fn resolved(base: Option<&str>, references: &[&str]) -> Vec<String> {
    let base = base.map_or(String::new(), |b| format!(r#"xml:base="{b}""#));
    let body: String = references
        .iter()
        .map(|r| format!(r#"<ex:p rdf:resource="{r}"/>"#))
        .collect();
    let text = doc(
        &base,
        &format!(r#"<rdf:Description rdf:about="http://ex.org/s">{body}</rdf:Description>"#),
    );
    parse(&text)
        .unwrap()
        .into_iter()
        .map(|t| match t.object {
            RawTerm::Iri(i) => i,
            other => panic!("{other:?}"),
        })
        .collect()
}

#[test]
fn resolution_rules() {
    let cases = [
        ("g", "http://a/b/c/g"),
        ("./g", "http://a/b/c/g"),
        ("g/", "http://a/b/c/g/"),
        ("/g", "http://a/g"),
        ("//g", "http://g"),
        ("?y", "http://a/b/c/d;p?y"),
        ("g?y", "http://a/b/c/g?y"),
        ("#s", "http://a/b/c/d;p?q#s"),
        ("g#s", "http://a/b/c/g#s"),
        ("", "http://a/b/c/d;p?q"),
        (".", "http://a/b/c/"),
        ("..", "http://a/b/"),
        ("../g", "http://a/b/g"),
        ("../../../g", "http://a/g"),
        ("g;x=1/../y", "http://a/b/c/y"),
        ("mailto:x@y", "mailto:x@y"),
    ];
    let references: Vec<&str> = cases.iter().map(|c| c.0).collect();
    let expected: Vec<&str> = cases.iter().map(|c| c.1).collect();
    assert_eq!(resolved(Some("http://a/b/c/d;p?q"), &references), expected);
    assert_eq!(resolved(Some("http://a"), &["g"]), ["http://a/g"]);
    // a relative base (the dialect's): names stay relative, and meet by local name
    assert_eq!(
        resolved(Some("bedroom"), &["#x", "other#x", "plain"]),
        ["bedroom#x", "other#x", "plain"]
    );
    assert_eq!(resolved(Some("bedroom#frag"), &["#x"]), ["bedroom#x"]);
    assert_eq!(resolved(None, &["#x", "plain"]), ["#x", "plain"]);
    let id = doc(
        r#"xml:base="http://ex.org/o#f""#,
        r#"<rdf:Description rdf:ID="i"><ex:p>v</ex:p></rdf:Description>"#,
    );
    assert_eq!(
        parse(&id).unwrap()[0].subject,
        RawTerm::Iri("http://ex.org/o#i".into())
    );
}

#[test]
fn blank_nodes_by_id_and_anonymous() {
    assert_eq!(
        reads(
            "",
            r#"<rdf:Description rdf:nodeID="n1">
  <ex:p rdf:nodeID="n2"/>
</rdf:Description>
<rdf:Description>
  <ex:p><rdf:Description/></ex:p>
</rdf:Description>
<rdf:Description rdf:nodeID="n2"><ex:q>v</ex:q></rdf:Description>"#
        ),
        [
            "3 _:n1 <http://ex.org/p> _:n2",
            "6 _:1 <http://ex.org/p> _:2",
            "8 _:n2 <http://ex.org/q> \"v\"",
        ]
    );
    let bad = doc("", r#"<rdf:Description rdf:nodeID="1x"/>"#);
    assert_eq!(failure(&bad).line, 2);
}

#[test]
fn nested_node_elements_are_objects() {
    assert_eq!(
        reads(
            "",
            r#"<rdf:Description rdf:about="http://ex.org/a">
  <ex:p>
    <owl:Class rdf:about="http://ex.org/C">
      <ex:q rdf:resource="http://ex.org/d"/>
    </owl:Class>
  </ex:p>
  <ex:r>
    <ex:Thing/>
  </ex:r>
</rdf:Description>"#
        ),
        [
            "3 <http://ex.org/a> <http://ex.org/p> <http://ex.org/C>",
            "4 <http://ex.org/C> <rdf:type> <owl:Class>",
            "5 <http://ex.org/C> <http://ex.org/q> <http://ex.org/d>",
            "8 <http://ex.org/a> <http://ex.org/r> _:1",
            "9 _:1 <rdf:type> <http://ex.org/Thing>",
        ]
    );
}

#[test]
fn parse_type_resource() {
    assert_eq!(
        reads(
            "",
            r#"<rdf:Description rdf:about="http://ex.org/a">
  <ex:p rdf:parseType="Resource">
    <ex:q>v</ex:q>
    <ex:r rdf:resource="http://ex.org/b"/>
  </ex:p>
  <ex:s rdf:parseType="Resource"/>
</rdf:Description>"#
        ),
        [
            "3 <http://ex.org/a> <http://ex.org/p> _:1",
            "4 _:1 <http://ex.org/q> \"v\"",
            "5 _:1 <http://ex.org/r> <http://ex.org/b>",
            "7 <http://ex.org/a> <http://ex.org/s> _:2",
        ]
    );
}

#[test]
fn parse_type_collection() {
    assert_eq!(
        reads(
            "",
            r#"<rdf:Description>
  <owl:members rdf:parseType="Collection">
    <rdf:Description rdf:about="http://ex.org/A"/>
    <rdf:Description rdf:about="http://ex.org/B"/>
    <ex:Thing/>
  </owl:members>
  <ex:empty rdf:parseType="Collection"/>
  <ex:empty2 rdf:parseType="Collection">
  </ex:empty2>
</rdf:Description>"#
        ),
        [
            // the list is made where the collection ends, with the collection's line
            "3 _:2 <owl:members> _:3",
            "3 _:3 <rdf:first> <http://ex.org/A>",
            "3 _:3 <rdf:rest> _:4",
            "3 _:4 <rdf:first> <http://ex.org/B>",
            "3 _:4 <rdf:rest> _:5",
            "3 _:5 <rdf:first> _:1",
            "6 _:1 <rdf:type> <http://ex.org/Thing>",
            "3 _:5 <rdf:rest> <rdf:nil>",
            "8 _:2 <http://ex.org/empty> <rdf:nil>",
            "9 _:2 <http://ex.org/empty2> <rdf:nil>",
        ]
    );
}

#[test]
fn parse_type_literal() {
    let text = doc(
        "",
        r#"<rdf:Description rdf:about="http://ex.org/a">
  <ex:p rdf:parseType="Literal"><b>bold</b> &amp; <i x="1">it<br/></i></ex:p>
  <ex:q rdf:parseType="Literal"/>
  <ex:r rdf:parseType="Other">t</ex:r>
</rdf:Description>"#,
    );
    let xml = "<rdf:XMLLiteral>";
    // oxrdfxml's value: the content's top elements declare the namespaces in scope, and an
    // empty element is written with its end tag
    assert_eq!(
        triples(&text),
        [
            format!(
                "3 <http://ex.org/a> <http://ex.org/p> {:?}^^{xml}",
                format!(r#"<b {HEAD}>bold</b> &amp; <i x="1" {HEAD}>it<br></br></i>"#)
            ),
            format!("4 <http://ex.org/a> <http://ex.org/q> \"\"^^{xml}"),
            format!("5 <http://ex.org/a> <http://ex.org/r> \"t\"^^{xml}"),
        ]
    );
}

#[test]
fn property_attributes_and_inherited_language() {
    assert_eq!(
        reads(
            r#"xml:lang="FR""#,
            r#"<rdf:Description rdf:about="http://ex.org/a" ex:name="n" rdf:type="http://ex.org/T">
  <ex:p ex:inner="i"/>
  <ex:p rdf:resource="http://ex.org/b" ex:more="m" xml:lang="de"/>
  <ex:l>fr</ex:l>
  <ex:l xml:lang="">none</ex:l>
  <ex:l rdf:datatype="http://ex.org/dt">typed</ex:l>
</rdf:Description>"#
        ),
        [
            "2 <http://ex.org/a> <http://ex.org/name> \"n\"@fr",
            "2 <http://ex.org/a> <rdf:type> <http://ex.org/T>",
            "3 <http://ex.org/a> <http://ex.org/p> _:1",
            "3 _:1 <http://ex.org/inner> \"i\"@fr",
            "4 <http://ex.org/a> <http://ex.org/p> <http://ex.org/b>",
            "4 <http://ex.org/b> <http://ex.org/more> \"m\"@de",
            "5 <http://ex.org/a> <http://ex.org/l> \"fr\"@fr",
            "6 <http://ex.org/a> <http://ex.org/l> \"none\"",
            "7 <http://ex.org/a> <http://ex.org/l> \"typed\"^^<http://ex.org/dt>",
        ]
    );
}

#[test]
fn rdf_li_numbering_per_node() {
    assert_eq!(
        reads(
            "",
            r#"<rdf:Seq rdf:about="http://ex.org/s">
  <rdf:li>a</rdf:li>
  <rdf:li rdf:resource="http://ex.org/b"/>
  <rdf:li><rdf:Bag><rdf:li>inner</rdf:li></rdf:Bag></rdf:li>
</rdf:Seq>"#
        ),
        [
            "2 <http://ex.org/s> <rdf:type> <rdf:Seq>",
            "3 <http://ex.org/s> <rdf:_1> \"a\"",
            "4 <http://ex.org/s> <rdf:_2> <http://ex.org/b>",
            "5 <http://ex.org/s> <rdf:_3> _:1",
            "5 _:1 <rdf:type> <rdf:Bag>",
            "5 _:1 <rdf:_1> \"inner\"",
        ]
    );
}

#[test]
fn reification_with_rdf_id_on_property() {
    assert_eq!(
        reads(
            r#"xml:base="http://ex.org/o""#,
            r#"<rdf:Description rdf:about="http://ex.org/a">
  <ex:p rdf:ID="st">v</ex:p>
</rdf:Description>"#
        ),
        [
            "3 <http://ex.org/o#st> <rdf:type> <rdf:Statement>",
            "3 <http://ex.org/o#st> <rdf:subject> <http://ex.org/a>",
            "3 <http://ex.org/o#st> <rdf:predicate> <http://ex.org/p>",
            "3 <http://ex.org/o#st> <rdf:object> \"v\"",
            "3 <http://ex.org/a> <http://ex.org/p> \"v\"",
        ]
    );
}

#[test]
fn entities_references_cdata_and_comments() {
    let text = r#"<?xml version="1.0"?>
<!DOCTYPE rdf:RDF [
    <!-- <!ENTITY fake "no"> -->
    <!ENTITY xsd "http://www.w3.org/2001/XMLSchema#" >
    <!ENTITY ex 'http://ex.org/'>
    <!ENTITY exa "&ex;a">
    <!ENTITY % param "ignored">
    <!ENTITY ext SYSTEM "http://ex.org/ext">
]>
<rdf:RDF xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#" xmlns:ex="&ex;">
  <!-- a comment with <ex:p>markup</ex:p> -->
  <rdf:Description rdf:about="&exa;">
    <ex:n rdf:datatype="&xsd;int">4&#50;</ex:n>
    <ex:t><![CDATA[<not> & markup]]> &lt;&#x41;&gt;</ex:t>
    <ex:u>a<!-- c -->b</ex:u>
  </rdf:Description>
</rdf:RDF>"#;
    assert_eq!(
        triples(text),
        [
            "13 <http://ex.org/a> <http://ex.org/n> \"42\"^^<xsd:int>",
            "14 <http://ex.org/a> <http://ex.org/t> \"<not> & markup <A>\"",
            "15 <http://ex.org/a> <http://ex.org/u> \"ab\"",
        ]
    );
    let undefined = doc("", r#"<rdf:Description rdf:about="&nope;"/>"#);
    let e = failure(&undefined);
    assert_eq!(e.line, 2, "{}", e.message);
    assert!(
        e.message.contains("undefined entity `&nope;`"),
        "{}",
        e.message
    );
    let in_text = doc(
        "",
        "<rdf:Description><ex:p>one\r\ntwo &amp; &bad;</ex:p></rdf:Description>",
    );
    let e = failure(&in_text);
    assert_eq!(e.line, 3, "{}", e.message);
    let bare_ampersand = doc(
        "",
        "<rdf:Description><ex:p>\nfish & chips</ex:p></rdf:Description>",
    );
    let e = failure(&bare_ampersand);
    assert_eq!(e.line, 3, "{}", e.message);
    assert!(e.message.contains("&amp;"), "{}", e.message);
}

#[test]
fn ontologenius_dialect() {
    let text = r##"<?xml version="1.0"?>
<rdf:RDF xmlns="living_room#"
     xml:base="living_room"
     xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#"
     xmlns:owl="http://www.w3.org/2002/07/owl#"
     xmlns:xml="http://www.w3.org/XML/1998/namespace"
     xmlns:rdfs="http://www.w3.org/2000/01/rdf-schema#">
    <owl:NamedIndividual rdf:about="living_room#box_l_0">
      <rdf:type rdf:resource="expe_ontologies#Box"/>
      <expe_ontologies:isOnTopOf rdf:resource="living_room#shelf_l_0"/>
      <expe_ontologies:hasSize rdf:datatype="float#float">0.5</expe_ontologies:hasSize>
      <expe_ontologies:n rdf:datatype="rdf#int">3</expe_ontologies:n>
      <objects:pose rdf:datatype="pose#approach">base_footprint,1.0</objects:pose>
      <objects:volume rdf:datatype="http://www.w3.org/2002/07/owl#real">2</objects:volume>
      <hasLocal xml:space="preserve">text</hasLocal>
      <hasAttribute objects:unknown="v"/>
    </owl:NamedIndividual>
    <expe_ontologies:Thing rdf:about="#t" undeclared:attr="x"/>
</rdf:RDF>"##;
    assert_eq!(
        triples(text),
        [
            "8 <living_room#box_l_0> <rdf:type> <owl:NamedIndividual>",
            "9 <living_room#box_l_0> <rdf:type> <expe_ontologies#Box>",
            "10 <living_room#box_l_0> <expe_ontologies:isOnTopOf> <living_room#shelf_l_0>",
            "11 <living_room#box_l_0> <expe_ontologies:hasSize> \"0.5\"^^<float#float>",
            "12 <living_room#box_l_0> <expe_ontologies:n> \"3\"^^<rdf#int>",
            "13 <living_room#box_l_0> <objects:pose> \"base_footprint,1.0\"^^<pose#approach>",
            "14 <living_room#box_l_0> <objects:volume> \"2\"^^<owl:real>",
            "15 <living_room#box_l_0> <living_room#hasLocal> \"text\"",
            "16 <living_room#box_l_0> <living_room#hasAttribute> _:1",
            "16 _:1 <objects:unknown> \"v\"",
            "18 <living_room#t> <rdf:type> <expe_ontologies:Thing>",
            "18 <living_room#t> <undeclared:attr> \"x\"",
        ]
    );
}

#[test]
fn undeclared_rdf_prefix_is_still_rdf() {
    let text = r#"<rdf:RDF><rdf:Description rdf:about="http://ex.org/a"><p:q rdf:resource="http://ex.org/b"/></rdf:Description></rdf:RDF>"#;
    assert_eq!(
        triples(text),
        ["1 <http://ex.org/a> <p:q> <http://ex.org/b>"]
    );
}

#[test]
fn root_node_element_without_rdf_rdf() {
    let text = r#"<owl:Class xmlns:owl="http://www.w3.org/2002/07/owl#" xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#" rdf:about="http://ex.org/C"/>"#;
    assert_eq!(
        triples(text),
        ["1 <http://ex.org/C> <rdf:type> <owl:Class>"]
    );
}

#[test]
fn whitespace_and_empty_literals() {
    let text = doc(
        "",
        "<rdf:Description rdf:about=\"http://ex.org/a\">\n  \n  <ex:e/>\n  <ex:f></ex:f>\n  <ex:g>  two\r\n lines </ex:g>\n  <ex:h>\n    <rdf:Description rdf:about=\"http://ex.org/b\"/>\n  </ex:h>\n</rdf:Description>",
    );
    assert_eq!(
        triples(&text),
        [
            "4 <http://ex.org/a> <http://ex.org/e> \"\"",
            "5 <http://ex.org/a> <http://ex.org/f> \"\"",
            "6 <http://ex.org/a> <http://ex.org/g> \"  two\\n lines \"",
            "8 <http://ex.org/a> <http://ex.org/h> <http://ex.org/b>",
        ]
    );
}

#[test]
fn malformed_xml_reports_the_right_line() {
    let mismatched = doc(
        "",
        "<rdf:Description rdf:about=\"http://ex.org/a\">\n  <ex:p>v</ex:q>\n</rdf:Description>",
    );
    let e = failure(&mismatched);
    assert_eq!(e.line, 3, "{}", e.message);
    assert!(e.message.contains("malformed XML"), "{}", e.message);

    let unclosed =
        doc("", "<rdf:Description rdf:about=\"a\">\n  <ex:p>v</ex:p>\n").replace("</rdf:RDF>", "");
    let e = failure(&unclosed);
    assert_eq!(e.line, 2, "{}", e.message);
    assert!(e.message.contains("never closed"), "{}", e.message);

    let broken_tag = doc("", "<rdf:Description\n  rdf:about=\"a\"\n  <ex:p/>");
    assert!(failure(&broken_tag).line >= 2);

    let bad_attribute = doc("", "\n<rdf:Description rdf:about=a/>");
    assert_eq!(failure(&bad_attribute).line, 3);
}

#[test]
fn rdf_constraint_violations_are_errors() {
    // the pre-pass's checks of an element's attributes, then oxrdfxml's of its content
    let cases = [
        (
            r#"<ex:p rdf:resource="http://ex.org/b">text</ex:p>"#,
            "Unexpected text",
        ),
        (
            r#"<ex:p rdf:resource="http://ex.org/b" rdf:datatype="http://ex.org/d"/>"#,
            "rdf:datatype applies to literals only and cannot be combined with rdf:resource",
        ),
        (
            r#"<ex:p rdf:nodeID="x"><rdf:Description/></ex:p>"#,
            "Unexpected node",
        ),
        (r#"<ex:p>text<rdf:Description/></ex:p>"#, "Unexpected node"),
        (
            r#"<ex:p><rdf:Description/><rdf:Description/></ex:p>"#,
            "Unexpected node",
        ),
        (
            r#"<ex:p rdf:parseType="Resource" rdf:resource="x"/>"#,
            "rdf:parseType cannot be combined with rdf:resource",
        ),
        (
            r#"<ex:p rdf:parseType="Collection" ex:a="1"/>"#,
            "rdf:parseType cannot be combined with property attributes",
        ),
        ("stray text", "Unexpected text"),
    ];
    for (property, expected) in cases {
        let text = doc(
            "",
            &format!("<rdf:Description>\n{property}\n</rdf:Description>"),
        );
        let e = failure(&text);
        assert_eq!(e.line, 3, "{property}: {}", e.message);
        assert!(e.message.contains(expected), "{property}: {}", e.message);
    }
    let node_resource = doc("", "\n<rdf:Description rdf:resource=\"x\"/>");
    let e = failure(&node_resource);
    assert_eq!(e.line, 3);
    assert!(
        e.message
            .contains("rdf:resource is not allowed on a node element")
    );
    let both_ids = doc("", r#"<rdf:Description rdf:about="x" rdf:nodeID="y"/>"#);
    assert_eq!(failure(&both_ids).line, 2);
    // oxrdfxml, lenient, reads a datatype beside a node element as no datatype
    let datatype_and_node = doc(
        "",
        r#"<rdf:Description><ex:p rdf:datatype="http://ex.org/d"><ex:N/></ex:p></rdf:Description>"#,
    );
    assert_eq!(triples(&datatype_and_node).len(), 2);
}

/// The repository's copy of the source corpora (`corpora/`, see its README).
fn corpus_root() -> std::path::PathBuf {
    std::path::PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../corpora"))
}

/// Every `.owl` file under `dir`, recursively, sorted.
fn owl_files(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(Result::ok)
        .map(|entry| entry.path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            owl_files(&path, out);
        } else if path.extension().is_some_and(|ext| ext == "owl") {
            out.push(path);
        }
    }
}

fn corpus_files() -> Vec<std::path::PathBuf> {
    let root = corpus_root();
    let mut files = Vec::new();
    owl_files(&root.join("sarthou_apartment/ontology"), &mut files);
    owl_files(&root.join("laas_expe_ontologies"), &mut files);
    files
}

fn read(path: &std::path::Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// `text` with its XML comments removed (they hold commented-out markup).
fn without_comments(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some((before, after)) = rest.split_once("<!--") {
        out.push_str(before);
        rest = after.split_once("-->").map_or("", |(_, tail)| tail);
    }
    out.push_str(rest);
    out
}

#[test]
fn every_corpus_file_parses() {
    let files = corpus_files();
    assert!(files.len() >= 23, "only {} corpus files found", files.len());
    for path in files {
        let text = read(&path);
        let triples =
            parse(&text).unwrap_or_else(|e| panic!("{}:{}: {}", path.display(), e.line, e.message));
        assert!(!triples.is_empty(), "{} gave no triple", path.display());
        // One triple per property element, plus one per typed node element: every
        // start tag but rdf:RDF, rdf:Description and collection items yields one.
        let markup = without_comments(&text);
        let tags = markup.matches('<').count()
            - markup.matches("</").count()
            - markup.matches("<?").count();
        let expected = tags - 1 - markup.matches("<rdf:Description").count();
        let items = triples.iter().filter(|t| t.predicate == RDF_FIRST).count();
        assert_eq!(
            triples.len(),
            expected + 2 * items,
            "{}: triple count",
            path.display()
        );
        let max_line = u32::try_from(text.lines().count()).unwrap_or(u32::MAX);
        assert!(triples.iter().all(|t| t.line >= 1 && t.line <= max_line));
    }
}

#[test]
fn living_room_counts() {
    let text = read(&corpus_root().join("sarthou_apartment/ontology/living_room.owl"));
    let triples = parse(&text).unwrap_or_else(|e| panic!("{}: {}", e.line, e.message));
    let count = |predicate: &str| triples.iter().filter(|t| t.predicate == predicate).count();
    // grep -c '<rdf:type' = 20, plus 20 owl:NamedIndividual and 1 owl:Ontology.
    assert_eq!(count(RDF_TYPE), 41);
    assert_eq!(count("expe_ontologies:isOnTopOf"), 6);
    assert_eq!(count("expe_ontologies:hasColor"), 21);
    assert_eq!(triples.len(), 124);
    let labels: Vec<_> = triples
        .iter()
        .filter(|t| t.predicate.ends_with("rdf-schema#label"))
        .map(|t| (t.line, term(&t.object)))
        .collect();
    assert_eq!(
        labels,
        [
            (59, "\"salon\"@fr".to_owned()),
            (60, "\"living room\"@en".to_owned())
        ]
    );
    let first = &triples[1];
    assert_eq!(
        (first.line, term(&first.subject), term(&first.object)),
        (
            55,
            "<living_room#room_l_living_room>".to_owned(),
            "<owl:NamedIndividual>".to_owned()
        )
    );
    assert!(
        triples
            .iter()
            .any(|t| t.subject == RawTerm::Iri("living_room#box_l_0".into())
                && t.predicate == "expe_ontologies:isOnTopOf"
                && t.object == RawTerm::Iri("living_room#shelf_l_0".into()))
    );
}

#[test]
fn garbage_and_truncated_inputs_never_panic() {
    let mut inputs: Vec<String> = [
        "",
        "<",
        "<<>>",
        "</a>",
        "<a",
        "<a b='",
        "<!DOCTYPE",
        "<!DOCTYPE x [<!ENTITY",
        "<!ENTITY a \"",
        "&",
        "&#;",
        "&#xZZ;",
        "<a>&#0;</a>",
        "<![CDATA[",
        "<!--",
        "<?x",
        "\u{feff}<rdf:RDF/>",
        "<rdf:RDF><rdf:Description rdf:nodeID=''/></rdf:RDF>",
        "<rdf:RDF><a:b><c:d><e:f><g:h/></e:f></c:d></a:b></rdf:RDF>",
        "<rdf:RDF><rdf:Description><p rdf:parseType='Literal'><x></p></rdf:Description>",
        "<rdf:RDF xml:base='http:'><rdf:Description rdf:about='../..//.'/></rdf:RDF>",
        "<rdf:RDF xml:base='http://a'><rdf:Description rdf:about='?#'/></rdf:RDF>",
        "\0\u{1}\u{7f}é<é:é é:é='é'/>",
    ]
    .into_iter()
    .map(str::to_owned)
    .collect();
    inputs.push("<a>".repeat(10_000));
    for path in corpus_files().iter().take(6) {
        let text = read(path);
        let step = (text.len() / 60).max(1);
        let mut cut = 0;
        while cut < text.len() {
            if let Some(prefix) = text.get(..cut) {
                inputs.push(prefix.to_owned());
            }
            if let (Some(a), Some(b)) = (text.get(..cut), text.get(cut + step..)) {
                inputs.push(format!("{a}{b}"));
            }
            cut += step;
        }
    }
    for input in &inputs {
        // Whatever the outcome, it must come back without panicking; errors have a line.
        if let Err(e) = parse(input) {
            assert!(!e.message.is_empty());
        }
    }
}

#[test]
fn onto_probability_is_the_probability_of_its_statement() {
    let text = r##"<rdf:RDF xmlns="scene#" xml:base="scene"
     xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#"
     xmlns:owl="http://www.w3.org/2002/07/owl#"
     xmlns:onto="ontologenius#">
  <owl:NamedIndividual rdf:about="#box" onto:probability="0.2">
    <isIn rdf:resource="#b2" onto:probability="0.5"/>
    <hasTail onto:probability="0.7" rdf:datatype="http://www.w3.org/2001/XMLSchema#integer">1</hasTail>
    <isOn rdf:ID="st" onto:probability="0.9" rdf:resource="#t"/>
  </owl:NamedIndividual>
</rdf:RDF>"##;
    let d = "^^<xsd:double>";
    assert_eq!(
        triples(text),
        [
            // on a node element it is a property attribute like any other
            "5 <scene#box> <rdf:type> <owl:NamedIndividual>".to_owned(),
            "5 <scene#box> <ontologenius#probability> \"0.2\"".to_owned(),
            "6 _:1 <rdf:type> <rdf:Statement>".to_owned(),
            "6 _:1 <rdf:subject> <scene#box>".to_owned(),
            "6 _:1 <rdf:predicate> <scene#isIn>".to_owned(),
            "6 _:1 <rdf:object> <scene#b2>".to_owned(),
            format!("6 _:1 <ontologenius#probability> \"0.5\"{d}"),
            "6 <scene#box> <scene#isIn> <scene#b2>".to_owned(),
            "7 _:2 <rdf:type> <rdf:Statement>".to_owned(),
            "7 _:2 <rdf:subject> <scene#box>".to_owned(),
            "7 _:2 <rdf:predicate> <scene#hasTail>".to_owned(),
            "7 _:2 <rdf:object> \"1\"^^<xsd:integer>".to_owned(),
            format!("7 _:2 <ontologenius#probability> \"0.7\"{d}"),
            "7 <scene#box> <scene#hasTail> \"1\"^^<xsd:integer>".to_owned(),
            "8 <scene#st> <rdf:type> <rdf:Statement>".to_owned(),
            "8 <scene#st> <rdf:subject> <scene#box>".to_owned(),
            "8 <scene#st> <rdf:predicate> <scene#isOn>".to_owned(),
            "8 <scene#st> <rdf:object> <scene#t>".to_owned(),
            format!("8 <scene#st> <ontologenius#probability> \"0.9\"{d}"),
            "8 <scene#box> <scene#isOn> <scene#t>".to_owned(),
        ]
    );
    // under an undeclared `onto:` it is no Ontologenius term: a fact about the object, as
    // RDF/XML says (and beside a datatype, an error)
    let undeclared = text.replace(r#"xmlns:onto="ontologenius#""#, "");
    assert_eq!(failure(&undeclared).line, 7);
    let without_text = undeclared.replace(
        r#"<hasTail onto:probability="0.7" rdf:datatype="http://www.w3.org/2001/XMLSchema#integer">1</hasTail>"#,
        "",
    );
    let all = triples(&without_text);
    assert!(
        all.contains(&"6 <scene#b2> <onto:probability> \"0.5\"".to_owned()),
        "{all:?}"
    );
}

#[test]
fn bare_names_legacy_attributes_and_nested_bases() {
    let text = r##"<rdf:RDF xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#" xml:base="http://ex.org/dir/">
  <Thing about="a" other="dropped">
    <isOn resource="b"/>
    <isIn xml:base="sub/"><rdf:Description rdf:about="c"/></isIn>
    <label xmlns="">text</label>
  </Thing>
  <rdf:Description rdf:about="d"><p parseType="Resource"><q>v</q></p></rdf:Description>
</rdf:RDF>"##;
    assert_eq!(
        triples(text),
        [
            "2 <http://ex.org/dir/a> <rdf:type> <Thing>",
            "3 <http://ex.org/dir/a> <isOn> <http://ex.org/dir/b>",
            "4 <http://ex.org/dir/a> <isIn> <http://ex.org/dir/sub/c>",
            "5 <http://ex.org/dir/a> <label> \"text\"",
            "7 <http://ex.org/dir/d> <p> _:1",
            "7 _:1 <q> \"v\"",
        ]
    );
}

#[test]
fn lines_survive_the_rewrite() {
    // a multi-line DOCTYPE (dropped), entity references (replaced), undeclared prefixes
    // (declared on the root), CRLF line ends, a comment: each statement keeps its line, and so
    // does an error oxrdfxml finds after them
    let text = "<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>\r\n<!DOCTYPE rdf:RDF [\r\n  \
                <!ENTITY ex \"http://ex.org/\">\r\n]>\r\n<rdf:RDF xmlns:rdf=\"http://www.w3.org/1999/02/22-rdf-syntax-ns#\">\r\n\
                <!-- a\r\ncomment -->\r\n<rdf:Description rdf:about=\"&ex;a\">\r\n  \
                <undeclared:p rdf:resource=\"&ex;b\"/>\r\n  <undeclared:q>two\r\nlines</undeclared:q>\r\n\
                  <undeclared:r\r\n     rdf:resource=\"&ex;c\"/>\r\n</rdf:Description>\r\n</rdf:RDF>\r\n";
    assert_eq!(
        triples(text),
        [
            "9 <http://ex.org/a> <undeclared:p> <http://ex.org/b>",
            "10 <http://ex.org/a> <undeclared:q> \"two\\nlines\"",
            "12 <http://ex.org/a> <undeclared:r> <http://ex.org/c>",
        ]
    );
    let broken = text.replace(
        "<undeclared:q>two",
        "<undeclared:q rdf:resource=\"&ex;d\">two",
    );
    let e = failure(&broken);
    assert_eq!(e.line, 10, "{}", e.message);
    assert!(e.message.contains("Unexpected text"), "{}", e.message);
}

#[test]
fn a_byte_order_mark_is_no_part_of_the_document() {
    // found by the differential fuzz target: a BOM then a carriage return cut a character
    let body = "<rdf:Description rdf:about=\"http://ex.org/a\"><ex:p>v</ex:p></rdf:Description>";
    let starts = [
        ("\u{feff}", 2),
        ("\u{feff}\r", 3),
        ("\u{feff}\r\n<?xml version=\"1.0\"?>\r", 4),
    ];
    for (start, line) in starts {
        assert_eq!(
            triples(&format!("{start}{}", doc("", body))),
            [format!("{line} <http://ex.org/a> <http://ex.org/p> \"v\"")]
        );
    }
    // and garbage after one, with no element, says nothing (it panicked)
    let garbage =
        "\u{feff}\r<?xml ve\0\0\0\0\0\0\0\u{1}rsion=\"1.0\"?>\n<!DOCTYPE rdg/1999/0m/2>\n";
    assert!(parse(garbage).is_ok_and(|t| t.is_empty()));
}
