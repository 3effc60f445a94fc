//! A tolerant RDF/XML parser.
//!
//! [`parse`] reads RDF/XML as Protégé / the OWL API writes it, and also the looser
//! dialect found in Ontologenius ontologies, and yields [`RawTriple`]s.
//!
//! # Supported syntax
//!
//! `rdf:RDF` root (or a single node element as root), namespace declarations,
//! `xml:base`, `xml:lang` (inherited, lower-cased, `xml:lang=""` resets it), node
//! elements (`rdf:Description` and typed node elements, which yield an `rdf:type`
//! triple), `rdf:about`, `rdf:ID`, `rdf:nodeID`, anonymous nodes, property elements
//! with `rdf:resource`, `rdf:nodeID`, `rdf:datatype`, nested node elements,
//! `rdf:parseType="Resource"`, `"Collection"` and `"Literal"` (any other value is
//! treated as `"Literal"`, as the RDF/XML grammar says), property attributes on node
//! elements and on empty property elements, `rdf:li` (numbered `rdf:_1`, `rdf:_2`…
//! per node element), reification through `rdf:ID` on property elements, internal
//! general entities declared in the DOCTYPE (`<!ENTITY xsd "http://…#">`), comments,
//! CDATA sections and character references.
//!
//! # Tolerance
//!
//! * A prefix that is never declared is not an error: the name is kept as the text
//!   `prefix:local` (for elements and attributes alike). The `rdf:` and `xml:` prefixes
//!   always mean the RDF and XML namespaces when undeclared.
//! * An unprefixed element name takes the default namespace (`xmlns="bedroom#"`) when
//!   one is declared, and is kept as its bare local name otherwise.
//! * Unprefixed attributes have no namespace; the legacy unqualified `about`, `ID`,
//!   `resource`, `parseType` and `type` are read as their `rdf:` forms, and any other
//!   unprefixed attribute is ignored. Attributes in the `xml:` namespace other than
//!   `xml:base` and `xml:lang` (e.g. `xml:space`) are ignored.
//! * Datatypes (`rdf:datatype`) are kept exactly as written after entity expansion
//!   (`float#float`, `rdf#int`, `pose#approach`…): the caller interprets them.
//! * A parse-type-literal value is the inner XML exactly as written in the file
//!   (no canonicalisation, no namespace declarations added).
//!
//! # IRI resolution policy
//!
//! Ontologenius files use bases such as `xml:base="bedroom"` that are not absolute
//! IRIs, so full RFC 3986 resolution cannot apply. A reference (`rdf:about`,
//! `rdf:resource`, `rdf:type` attribute, nested `xml:base`) is resolved as follows:
//!
//! 1. a reference that is already absolute (starts with a scheme such as `http:`,
//!    `urn:`, `file:`) is kept as is;
//! 2. when the in-scope base is absolute, the reference is resolved against it
//!    (RFC 3986 section 5.2, with dot-segment removal);
//! 3. otherwise (relative base, or no base at all): a bare fragment `#x` becomes
//!    `<base>#x` (the base without its own fragment; just `#x` with no base), an empty
//!    reference becomes the base, and anything else, notably `bedroom#room_B_table_0`
//!    or `table_O_1`, is kept exactly as written.
//!
//! `rdf:ID="x"` always becomes `<base>#x` (`#x` when there is no base). Element and
//! attribute names are namespace + local name, never resolved.
//!
//! # Blank nodes
//!
//! `rdf:nodeID` labels are kept as written (they must be XML names, so they never start
//! with a digit); anonymous nodes, collection cells and `parseType="Resource"` objects get
//! the decimal labels `1`, `2`, … so the two can never collide within one file.
//!
//! # Lines
//!
//! Each triple carries the 1-based line where its property element starts; `rdf:type`
//! triples of typed node elements and triples of property attributes carry the line of
//! their node element, and collection `rdf:first`/`rdf:rest` triples the line of the item.

use std::borrow::Cow;
use std::collections::HashMap;
use std::rc::Rc;

use super::entities::{self, ExpansionBudget};
use quick_xml::Reader;
use quick_xml::escape::{EscapeError, resolve_predefined_entity, unescape_with};
use quick_xml::events::{BytesStart, Event};

use super::raw::{ParseError, RawTerm, RawTriple};

/// The RDF namespace.
const RDF_NS: &str = "http://www.w3.org/1999/02/22-rdf-syntax-ns#";
/// The XML namespace (bound to the `xml` prefix by definition).
const XML_NS: &str = "http://www.w3.org/XML/1998/namespace";
/// `rdf:type`.
const RDF_TYPE: &str = "http://www.w3.org/1999/02/22-rdf-syntax-ns#type";
/// `rdf:first`.
const RDF_FIRST: &str = "http://www.w3.org/1999/02/22-rdf-syntax-ns#first";
/// `rdf:rest`.
const RDF_REST: &str = "http://www.w3.org/1999/02/22-rdf-syntax-ns#rest";
/// `rdf:nil`.
const RDF_NIL: &str = "http://www.w3.org/1999/02/22-rdf-syntax-ns#nil";
/// `rdf:XMLLiteral`.
const RDF_XML_LITERAL: &str = "http://www.w3.org/1999/02/22-rdf-syntax-ns#XMLLiteral";
/// `rdf:Statement`.
const RDF_STATEMENT: &str = "http://www.w3.org/1999/02/22-rdf-syntax-ns#Statement";
/// `rdf:subject`.
const RDF_SUBJECT: &str = "http://www.w3.org/1999/02/22-rdf-syntax-ns#subject";
/// `rdf:predicate`.
const RDF_PREDICATE: &str = "http://www.w3.org/1999/02/22-rdf-syntax-ns#predicate";
/// `rdf:object`.
const RDF_OBJECT: &str = "http://www.w3.org/1999/02/22-rdf-syntax-ns#object";

/// Parses RDF/XML text, tolerating the Ontologenius dialect.
///
/// Returns every statement of the document in reading order, each with the line it was
/// read on (see the module documentation for the naming and IRI policies). Fails with
/// the line and a description of the problem on malformed XML (mismatched or unclosed
/// tags, undefined entities…) and on constructs RDF/XML forbids (text next to a nested
/// node element, `rdf:resource` on a property element with content or a datatype…).
/// Never panics.
pub fn parse(text: &str) -> Result<Vec<RawTriple>, ParseError> {
    Parser::new(text).run()
}

/// Builds a [`ParseError`].
/// The `xmlns:prefix="namespace"` declarations of a document, in order (for CURIEs in names;
/// a scan of the text, good enough for that and cheap).
pub fn namespace_declarations(text: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let mut rest = text;
    while let Some(at) = rest.find("xmlns:") {
        rest = &rest[at + 6..];
        let Some((prefix, after)) = rest.split_once('=') else {
            break;
        };
        let after = after.trim_start();
        let Some(quote) = after.chars().next().filter(|c| matches!(c, '"' | '\'')) else {
            continue;
        };
        if let Some((ns, _)) = after[1..].split_once(quote) {
            let prefix = prefix.trim();
            if !prefix.is_empty() && !prefix.contains(char::is_whitespace) {
                out.push((prefix.to_string(), ns.to_string()));
            }
        }
    }
    out
}

fn error(line: u32, message: impl Into<String>) -> ParseError {
    ParseError {
        line,
        message: message.into(),
    }
}

/// Maps byte offsets to 1-based line numbers in O(log n).
struct LineIndex {
    /// Byte offsets of every `\n`.
    newlines: Vec<usize>,
}

impl LineIndex {
    /// Indexes the line breaks of `text`.
    fn new(text: &str) -> Self {
        let newlines = text
            .bytes()
            .enumerate()
            .filter_map(|(i, b)| (b == b'\n').then_some(i))
            .collect();
        Self { newlines }
    }

    /// The line of the byte at `offset`.
    fn line(&self, offset: u64) -> u32 {
        let offset = usize::try_from(offset).unwrap_or(usize::MAX);
        let line = self.newlines.partition_point(|&nl| nl < offset) + 1;
        u32::try_from(line).unwrap_or(u32::MAX)
    }
}

/// What an open element is, for the grammar.
enum Frame {
    /// The `rdf:RDF` wrapper: its children are node elements.
    Root,
    /// A node element (or a `parseType="Resource"` property): children are property elements.
    Node {
        /// The node the properties are about.
        subject: RawTerm,
        /// Last `rdf:li` number used.
        li: u32,
    },
    /// A property element whose object is not known yet: a literal or a nested node.
    Property(Property),
    /// A `parseType="Collection"` property element: children are the list items.
    Collection(Collection),
    /// A property element that must stay empty (it has `rdf:resource`, `rdf:nodeID` or
    /// property attributes); the text says which.
    Empty(&'static str),
}

/// An open property element whose object is a literal or a nested node element.
struct Property {
    /// Subject of the statement.
    subject: RawTerm,
    /// Predicate IRI text.
    predicate: String,
    /// Line of the property element.
    line: u32,
    /// `rdf:datatype`, as written.
    datatype: Option<String>,
    /// Language in scope.
    lang: Option<Rc<str>>,
    /// Text content read so far.
    text: String,
    /// Whether a nested node element was the object.
    has_object: bool,
    /// Reification IRI from `rdf:ID`.
    reify: Option<Reification>,
}

/// An open `parseType="Collection"` property element.
struct Collection {
    /// Subject of the statement.
    subject: RawTerm,
    /// Predicate IRI text.
    predicate: String,
    /// Line of the property element.
    line: u32,
    /// Reification IRI from `rdf:ID`.
    reify: Option<Reification>,
    /// Last list cell made and the line of its item.
    last: Option<(RawTerm, u32)>,
}

/// One open element.
struct Element {
    /// Its role in the grammar.
    frame: Frame,
    /// Length of the namespace binding stack before this element's declarations.
    ns_len: usize,
    /// `xml:base` in scope.
    base: Option<Rc<str>>,
    /// `xml:lang` in scope.
    lang: Option<Rc<str>>,
    /// The qualified name, for messages.
    name: String,
    /// Line of the start tag.
    line: u32,
}

/// The RDF syntax attributes of one element and its property attributes, values unescaped.
#[derive(Default)]
struct Attributes {
    /// `rdf:about`.
    about: Option<String>,
    /// `rdf:ID`.
    id: Option<String>,
    /// `rdf:nodeID`.
    node_id: Option<String>,
    /// `rdf:resource`.
    resource: Option<String>,
    /// `rdf:datatype`.
    datatype: Option<String>,
    /// `rdf:parseType`.
    parse_type: Option<String>,
    /// Property attributes: predicate IRI text and literal value.
    properties: Vec<(String, String)>,
}

/// Scope of a new element: the base and language it sees.
struct Scope {
    /// `xml:base` in scope.
    base: Option<Rc<str>>,
    /// `xml:lang` in scope.
    lang: Option<Rc<str>>,
}

/// The parser state.
struct Parser<'a> {
    /// The whole input.
    text: &'a str,
    /// The XML tokenizer.
    reader: Reader<&'a [u8]>,
    /// Offset to line mapping.
    lines: LineIndex,
    /// Internal general entities from the DOCTYPE.
    entities: HashMap<String, String>,
    /// What entity references have added to the document so far.
    expansion: ExpansionBudget,
    /// Namespace bindings in scope, innermost last (`""` is the default namespace).
    namespaces: Vec<(String, String)>,
    /// Open elements.
    stack: Vec<Element>,
    /// Output.
    triples: Vec<RawTriple>,
    /// Counter for fresh blank node labels.
    blank_counter: u64,
}

impl<'a> Parser<'a> {
    /// A parser over `text`.
    fn new(text: &'a str) -> Self {
        Self {
            text,
            reader: Reader::from_str(text),
            lines: LineIndex::new(text),
            entities: HashMap::new(),
            expansion: ExpansionBudget::default(),
            namespaces: Vec::new(),
            stack: Vec::new(),
            triples: Vec::new(),
            blank_counter: 0,
        }
    }

    /// Reads the whole document.
    fn run(mut self) -> Result<Vec<RawTriple>, ParseError> {
        loop {
            let position = self.reader.buffer_position();
            let event = self.reader.read_event().map_err(|e| self.xml_error(&e))?;
            match event {
                Event::Start(start) => self.start(&start, position, false)?,
                Event::Empty(start) => self.start(&start, position, true)?,
                Event::End(_) => self.end(position)?,
                Event::Text(text) => {
                    let raw = utf8(&text, self.lines.line(position))?;
                    let value = self.unescape(raw, position)?;
                    self.text(&value, raw, position)?;
                }
                Event::CData(data) => {
                    let raw = utf8(&data, self.lines.line(position))?;
                    let value = normalize_line_ends(raw);
                    self.text(&value, raw, position)?;
                }
                Event::DocType(doctype) => {
                    let raw = utf8(&doctype, self.lines.line(position))?;
                    self.declare_entities(raw, self.lines.line(position))?;
                }
                Event::Eof => break,
                Event::Decl(_) | Event::PI(_) | Event::Comment(_) => {}
            }
        }
        if let Some(open) = self.stack.last() {
            return Err(error(
                open.line,
                format!(
                    "element <{}> opened on line {} is never closed (unexpected end of input)",
                    open.name, open.line
                ),
            ));
        }
        Ok(self.triples)
    }

    /// Turns a tokenizer error into a [`ParseError`] at the error's position.
    fn xml_error(&self, e: &quick_xml::Error) -> ParseError {
        let line = self.lines.line(self.reader.error_position());
        error(line, format!("malformed XML: {e}"))
    }

    /// Records the internal general entities of a DOCTYPE; an entity whose replacement text
    /// would pass [`entities::MAX_ENTITY_BYTES`] is an error, found before anything expands.
    fn declare_entities(&mut self, doctype: &str, line: u32) -> Result<(), ParseError> {
        for (name, value) in entity_declarations(doctype) {
            entities::check_declaration(name, value, |n| self.entity_len(n))
                .map_err(|m| error(line, m))?;
            // An entity may use entities declared before it; keep the text when it can't.
            let expanded = match unescape_with(value, |n| self.resolve_entity(n)) {
                Ok(v) => v.into_owned(),
                Err(_) => value.to_owned(),
            };
            // The first declaration of an entity is binding (XML 1.0 section 4.2).
            self.entities.entry(name.to_owned()).or_insert(expanded);
        }
        Ok(())
    }

    /// The length of an entity's replacement text, if it is known.
    fn entity_len(&self, name: &str) -> Option<usize> {
        self.resolve_entity(name).map(str::len)
    }

    /// `raw` with its references expanded, charged to the document's expansion budget
    /// (checked before expanding).
    fn expand_references(&mut self, raw: &str) -> Result<Result<String, EscapeError>, String> {
        let len = entities::expanded_len(raw, |n| self.entity_len(n));
        self.expansion.charge(raw.len(), len)?;
        Ok(unescape_with(raw, |n| self.resolve_entity(n)).map(|v| v.into_owned()))
    }

    /// The replacement text of a predefined or declared entity.
    fn resolve_entity(&self, name: &str) -> Option<&str> {
        resolve_predefined_entity(name).or_else(|| self.entities.get(name).map(String::as_str))
    }

    /// Normalizes line ends and expands references in text read at `position`.
    fn unescape(&mut self, raw: &str, position: u64) -> Result<String, ParseError> {
        let normalized = normalize_line_ends(raw);
        let expanded = self
            .expand_references(&normalized)
            .map_err(|m| error(self.lines.line(position), m))?;
        match expanded {
            Ok(value) => Ok(value),
            Err(e) => {
                let (offset, message) = describe_escape_error(&e);
                let before = normalized.get(..offset).unwrap_or("");
                let newlines = u32::try_from(before.matches('\n').count()).unwrap_or(0);
                let line = self.lines.line(position).saturating_add(newlines);
                Err(error(line, message))
            }
        }
    }

    /// The namespace bound to `prefix` (`""` for the default namespace), if any.
    fn namespace(&self, prefix: &str) -> Option<&str> {
        self.namespaces
            .iter()
            .rev()
            .find(|(p, _)| p == prefix)
            .map(|(_, ns)| ns.as_str())
            .filter(|ns| !ns.is_empty())
    }

    /// Expands a qualified name into IRI text (see the module doc for undeclared prefixes).
    fn expand(&self, qname: &str, use_default: bool) -> String {
        match qname.split_once(':') {
            Some((prefix, local)) => match self.namespace(prefix) {
                Some(ns) => format!("{ns}{local}"),
                None if prefix == "rdf" => format!("{RDF_NS}{local}"),
                None if prefix == "xml" => format!("{XML_NS}{local}"),
                None => qname.to_owned(),
            },
            None => match self.namespace("").filter(|_| use_default) {
                Some(ns) => format!("{ns}{qname}"),
                None => qname.to_owned(),
            },
        }
    }

    /// A fresh blank node.
    fn fresh_blank(&mut self) -> RawTerm {
        self.blank_counter += 1;
        RawTerm::Blank(self.blank_counter.to_string())
    }

    /// Appends one triple.
    fn emit(&mut self, subject: RawTerm, predicate: &str, object: RawTerm, line: u32) {
        self.triples.push(RawTriple {
            subject,
            predicate: predicate.to_owned(),
            object,
            line,
        });
    }

    /// Appends a statement, and its reification when the property element had `rdf:ID`.
    fn emit_statement(
        &mut self,
        subject: RawTerm,
        predicate: String,
        object: RawTerm,
        line: u32,
        reify: Option<Reification>,
    ) {
        if let Some(Reification { node, probability }) = reify {
            let rdf_statement = RawTerm::Iri(RDF_STATEMENT.to_owned());
            self.emit(node.clone(), RDF_TYPE, rdf_statement, line);
            self.emit(node.clone(), RDF_SUBJECT, subject.clone(), line);
            let predicate_iri = RawTerm::Iri(predicate.clone());
            self.emit(node.clone(), RDF_PREDICATE, predicate_iri, line);
            self.emit(node.clone(), RDF_OBJECT, object.clone(), line);
            if let Some(p) = probability {
                let value = RawTerm::Literal {
                    value: p,
                    datatype: Some(XSD_DOUBLE.to_owned()),
                    lang: None,
                };
                self.emit(node, ONTOLOGENIUS_PROBABILITY, value, line);
            }
        }
        self.triples.push(RawTriple {
            subject,
            predicate,
            object,
            line,
        });
    }

    /// Handles a start tag (or an empty-element tag when `empty`) read at `position`.
    fn start(
        &mut self,
        tag: &BytesStart<'_>,
        position: u64,
        empty: bool,
    ) -> Result<(), ParseError> {
        let line = self.lines.line(position);
        let name = utf8(tag.name().into_inner(), line)?.to_owned();
        let ns_len = self.namespaces.len();
        let raw_attributes = self.read_attributes(tag, line)?;
        let (scope, attributes) = self.classify_attributes(raw_attributes, line)?;
        let iri = self.expand(&name, true);
        let frame = match self.stack.last().map(|e| &e.frame) {
            None if iri.strip_prefix(RDF_NS) == Some("RDF") => Frame::Root,
            None | Some(Frame::Root | Frame::Property(_) | Frame::Collection(_)) => {
                self.node_element(&iri, attributes, &scope, line)?
            }
            Some(Frame::Node { .. }) => {
                match self.property_element(iri, attributes, &scope, line, empty)? {
                    Some(frame) => frame,
                    None => {
                        // A parse-type-literal element, read to its end tag already.
                        self.namespaces.truncate(ns_len);
                        return Ok(());
                    }
                }
            }
            Some(Frame::Empty(why)) => {
                let parent = self.stack.last().map_or("", |e| e.name.as_str());
                return Err(error(
                    line,
                    format!("property element <{parent}> has {why}, so it cannot contain <{name}>"),
                ));
            }
        };
        self.stack.push(Element {
            frame,
            ns_len,
            base: scope.base,
            lang: scope.lang,
            name,
            line,
        });
        if empty {
            self.end(position)?;
        }
        Ok(())
    }

    /// Reads the attributes of `tag`, binding its namespace declarations on the way.
    fn read_attributes(
        &mut self,
        tag: &BytesStart<'_>,
        line: u32,
    ) -> Result<Vec<(String, String)>, ParseError> {
        let mut attributes = Vec::new();
        for attribute in tag.attributes() {
            let attribute =
                attribute.map_err(|e| error(line, format!("malformed XML attribute: {e}")))?;
            let key = utf8(attribute.key.into_inner(), line)?;
            let raw = utf8(&attribute.value, line)?;
            let expanded = self
                .expand_references(&normalize_attribute(raw))
                .map_err(|m| error(line, format!("{m} in attribute {key}")))?;
            let value = match expanded {
                Ok(value) => value,
                Err(e) => {
                    let (_, message) = describe_escape_error(&e);
                    return Err(error(line, format!("{message} in attribute {key}")));
                }
            };
            if key == "xmlns" {
                self.namespaces.push((String::new(), value));
            } else if let Some(prefix) = key.strip_prefix("xmlns:") {
                self.namespaces.push((prefix.to_owned(), value));
            } else {
                attributes.push((key.to_owned(), value));
            }
        }
        Ok(attributes)
    }

    /// Sorts attributes into scope (`xml:base`, `xml:lang`), RDF syntax and properties.
    fn classify_attributes(
        &self,
        raw: Vec<(String, String)>,
        line: u32,
    ) -> Result<(Scope, Attributes), ParseError> {
        let parent = self.stack.last();
        let mut scope = Scope {
            base: parent.and_then(|e| e.base.clone()),
            lang: parent.and_then(|e| e.lang.clone()),
        };
        let mut attributes = Attributes::default();
        for (key, value) in raw {
            let iri = if key.contains(':') {
                self.expand(&key, false)
            } else if matches!(
                key.as_str(),
                "about" | "ID" | "resource" | "parseType" | "type"
            ) {
                format!("{RDF_NS}{key}")
            } else {
                continue; // An unqualified attribute with no RDF meaning.
            };
            if let Some(local) = iri.strip_prefix(XML_NS) {
                match local {
                    "base" => scope.base = Some(resolve(scope.base.as_deref(), &value).into()),
                    "lang" if value.is_empty() => scope.lang = None,
                    "lang" => scope.lang = Some(value.to_lowercase().into()),
                    _ => {} // xml:space and friends.
                }
                continue;
            }
            let slot = match iri.strip_prefix(RDF_NS) {
                Some("about") => &mut attributes.about,
                Some("ID") => &mut attributes.id,
                Some("nodeID") => &mut attributes.node_id,
                Some("resource") => &mut attributes.resource,
                Some("datatype") => &mut attributes.datatype,
                Some("parseType") => &mut attributes.parse_type,
                Some("bagID" | "aboutEach" | "aboutEachPrefix") => continue,
                Some("li") => return Err(error(line, "rdf:li cannot be used as an attribute")),
                _ => {
                    attributes.properties.push((iri, value));
                    continue;
                }
            };
            *slot = Some(value);
        }
        Ok((scope, attributes))
    }

    /// Starts a node element: finds its subject, links it to its parent and emits the
    /// triples of its type and property attributes.
    fn node_element(
        &mut self,
        iri: &str,
        attributes: Attributes,
        scope: &Scope,
        line: u32,
    ) -> Result<Frame, ParseError> {
        for (value, name) in [
            (&attributes.resource, "rdf:resource"),
            (&attributes.datatype, "rdf:datatype"),
            (&attributes.parse_type, "rdf:parseType"),
        ] {
            if value.is_some() {
                return Err(error(
                    line,
                    format!("{name} is not allowed on a node element"),
                ));
            }
        }
        let base = scope.base.as_deref();
        let subject = match (attributes.about, attributes.id, attributes.node_id) {
            (None, None, None) => self.fresh_blank(),
            (Some(about), None, None) => RawTerm::Iri(resolve(base, &about)),
            (None, Some(id), None) => RawTerm::Iri(id_iri(base, &id)),
            (None, None, Some(label)) => blank_label(&label, line)?,
            _ => {
                return Err(error(
                    line,
                    "a node element can have only one of rdf:about, rdf:ID and rdf:nodeID",
                ));
            }
        };
        self.attach(&subject, line)?;
        if iri.strip_prefix(RDF_NS) != Some("Description") {
            self.emit(
                subject.clone(),
                RDF_TYPE,
                RawTerm::Iri(iri.to_owned()),
                line,
            );
        }
        self.property_attributes(&subject, attributes.properties, scope, line);
        Ok(Frame::Node { subject, li: 0 })
    }

    /// Emits the triples of property attributes about `subject`.
    fn property_attributes(
        &mut self,
        subject: &RawTerm,
        properties: Vec<(String, String)>,
        scope: &Scope,
        line: u32,
    ) {
        for (predicate, value) in properties {
            let object = if predicate == RDF_TYPE {
                RawTerm::Iri(resolve(scope.base.as_deref(), &value))
            } else {
                RawTerm::Literal {
                    value,
                    datatype: None,
                    lang: scope.lang.as_deref().map(str::to_owned),
                }
            };
            self.emit(subject.clone(), &predicate, object, line);
        }
    }

    /// Makes the node `object`, starting on `line`, the object of the enclosing property
    /// element or the next item of the enclosing collection.
    fn attach(&mut self, object: &RawTerm, line: u32) -> Result<(), ParseError> {
        let cell = match self.stack.last().map(|e| &e.frame) {
            Some(Frame::Collection(_)) => self.fresh_blank(),
            _ => return self.attach_to_property(object, line),
        };
        let Some(Element {
            frame: Frame::Collection(collection),
            ..
        }) = self.stack.last_mut()
        else {
            return Ok(());
        };
        let previous = collection.last.replace((cell.clone(), line));
        let head = (
            collection.subject.clone(),
            collection.predicate.clone(),
            collection.line,
            collection.reify.take(),
        );
        match previous {
            None => self.emit_statement(head.0, head.1, cell.clone(), head.2, head.3),
            Some((previous, _)) => self.emit(previous, RDF_REST, cell.clone(), line),
        }
        self.emit(cell, RDF_FIRST, object.clone(), line);
        Ok(())
    }

    /// Makes the node `object` the object of the enclosing property element, if any.
    fn attach_to_property(&mut self, object: &RawTerm, line: u32) -> Result<(), ParseError> {
        let Some(Element {
            frame: Frame::Property(property),
            name,
            ..
        }) = self.stack.last_mut()
        else {
            return Ok(());
        };
        let problem = if property.has_object {
            Some("more than one node element")
        } else if !property.text.trim().is_empty() {
            Some("both text and a node element")
        } else if property.datatype.is_some() {
            Some("rdf:datatype and a node element")
        } else {
            None
        };
        if let Some(problem) = problem {
            return Err(error(
                line,
                format!("property element <{name}> has {problem}"),
            ));
        }
        property.has_object = true;
        property.text.clear();
        let subject = property.subject.clone();
        let predicate = property.predicate.clone();
        let property_line = property.line;
        let reify = property.reify.take();
        self.emit_statement(subject, predicate, object.clone(), property_line, reify);
        Ok(())
    }

    /// Starts a property element. Returns the frame to push, or `None` when the element
    /// was a parse-type-literal one and has been read to its end already.
    fn property_element(
        &mut self,
        iri: String,
        attributes: Attributes,
        scope: &Scope,
        line: u32,
        empty: bool,
    ) -> Result<Option<Frame>, ParseError> {
        let Some(Element {
            frame: Frame::Node { subject, li },
            ..
        }) = self.stack.last_mut()
        else {
            return Err(error(
                line,
                "internal: property element outside a node element",
            ));
        };
        let subject = subject.clone();
        let predicate = if iri.strip_prefix(RDF_NS) == Some("li") {
            *li = li.saturating_add(1);
            format!("{RDF_NS}_{li}")
        } else {
            iri
        };
        // Ontologenius' `onto:probability` is the probability of this statement: kept on its
        // reification, never as a property attribute of the object
        let mut attributes = attributes;
        let probability = attributes
            .properties
            .iter()
            .position(|(p, _)| p.ends_with(ONTOLOGENIUS_PROBABILITY_SUFFIX))
            .map(|i| attributes.properties.remove(i).1);
        let node = attributes
            .id
            .as_deref()
            .map(|id| RawTerm::Iri(id_iri(scope.base.as_deref(), id)));
        let reify = match (node, probability) {
            (None, None) => None,
            (Some(node), probability) => Some(Reification { node, probability }),
            (None, probability) => Some(Reification {
                node: self.fresh_blank(),
                probability,
            }),
        };
        let head = Head {
            subject,
            predicate,
            line,
            reify,
        };
        match attributes.parse_type.clone() {
            Some(kind) => self.parse_type_property(head, &kind, attributes, empty),
            None => self.plain_property(head, attributes, scope).map(Some),
        }
    }

    /// Starts a property element with `rdf:parseType`.
    fn parse_type_property(
        &mut self,
        head: Head,
        kind: &str,
        attributes: Attributes,
        empty: bool,
    ) -> Result<Option<Frame>, ParseError> {
        let extra = if attributes.resource.is_some() {
            Some("rdf:resource")
        } else if attributes.node_id.is_some() {
            Some("rdf:nodeID")
        } else if attributes.datatype.is_some() {
            Some("rdf:datatype")
        } else if !attributes.properties.is_empty() {
            Some("property attributes")
        } else {
            None
        };
        if let Some(extra) = extra {
            return Err(error(
                head.line,
                format!("rdf:parseType=\"{kind}\" cannot be combined with {extra}"),
            ));
        }
        match kind {
            "Resource" => {
                let node = self.fresh_blank();
                self.emit_statement(
                    head.subject,
                    head.predicate,
                    node.clone(),
                    head.line,
                    head.reify,
                );
                Ok(Some(Frame::Node {
                    subject: node,
                    li: 0,
                }))
            }
            "Collection" => Ok(Some(Frame::Collection(Collection {
                subject: head.subject,
                predicate: head.predicate,
                line: head.line,
                reify: head.reify,
                last: None,
            }))),
            _ => {
                let value = if empty {
                    String::new()
                } else {
                    self.capture_literal(head.line)?
                };
                let object = RawTerm::Literal {
                    value,
                    datatype: Some(RDF_XML_LITERAL.to_owned()),
                    lang: None,
                };
                self.emit_statement(head.subject, head.predicate, object, head.line, head.reify);
                Ok(None)
            }
        }
    }

    /// Starts a property element without `rdf:parseType`.
    fn plain_property(
        &mut self,
        head: Head,
        attributes: Attributes,
        scope: &Scope,
    ) -> Result<Frame, ParseError> {
        let why = if attributes.resource.is_some() {
            "rdf:resource"
        } else if attributes.node_id.is_some() {
            "rdf:nodeID"
        } else if !attributes.properties.is_empty() {
            "property attributes"
        } else {
            return Ok(Frame::Property(Property {
                subject: head.subject,
                predicate: head.predicate,
                line: head.line,
                datatype: attributes.datatype,
                lang: scope.lang.clone(),
                text: String::new(),
                has_object: false,
                reify: head.reify,
            }));
        };
        if attributes.datatype.is_some() {
            return Err(error(
                head.line,
                format!("rdf:datatype applies to literals only and cannot be combined with {why}"),
            ));
        }
        let object = match (attributes.resource, attributes.node_id) {
            (Some(_), Some(_)) => {
                return Err(error(
                    head.line,
                    "a property element cannot have both rdf:resource and rdf:nodeID",
                ));
            }
            (Some(resource), None) => RawTerm::Iri(resolve(scope.base.as_deref(), &resource)),
            (None, Some(label)) => blank_label(&label, head.line)?,
            (None, None) => self.fresh_blank(),
        };
        self.emit_statement(
            head.subject,
            head.predicate,
            object.clone(),
            head.line,
            head.reify,
        );
        self.property_attributes(&object, attributes.properties, scope, head.line);
        Ok(Frame::Empty(why))
    }

    /// Reads the content of a parse-type-literal element up to its end tag and returns it
    /// as written. `line` is the line of its start tag.
    fn capture_literal(&mut self, line: u32) -> Result<String, ParseError> {
        let start = self.reader.buffer_position();
        let mut depth = 0usize;
        loop {
            let position = self.reader.buffer_position();
            match self.reader.read_event().map_err(|e| self.xml_error(&e))? {
                Event::Start(_) => depth += 1,
                Event::End(_) if depth == 0 => {
                    let range = usize::try_from(start)
                        .ok()
                        .zip(usize::try_from(position).ok());
                    let content = range.and_then(|(a, b)| self.text.get(a..b)).unwrap_or("");
                    return Ok(normalize_line_ends(content).into_owned());
                }
                Event::End(_) => depth -= 1,
                Event::Eof => {
                    return Err(error(
                        line,
                        format!(
                            "parse-type-literal element opened on line {line} is never closed \
                             (unexpected end of input)"
                        ),
                    ));
                }
                _ => {}
            }
        }
    }

    /// Handles text (or CDATA) content: `value` is the decoded text, `raw` as written,
    /// read at `position`.
    fn text(&mut self, value: &str, raw: &str, position: u64) -> Result<(), ParseError> {
        let blank = value.trim().is_empty();
        let Some(top) = self.stack.last_mut() else {
            return Ok(()); // Outside the root element: the tokenizer vouches for it.
        };
        let problem = match &mut top.frame {
            Frame::Property(property) if !property.has_object => {
                property.text.push_str(value);
                return Ok(());
            }
            _ if blank => return Ok(()),
            Frame::Property(_) => "text next to its node element",
            Frame::Empty(why) => *why,
            Frame::Root | Frame::Node { .. } | Frame::Collection(_) => "",
        };
        let at = position.saturating_add(first_non_space(raw));
        let message = if problem.is_empty() {
            format!("unexpected text {:?} in <{}>", snippet(value), top.name)
        } else {
            format!(
                "property element <{}> has {problem}, so it cannot contain the text {:?}",
                top.name,
                snippet(value)
            )
        };
        Err(error(self.lines.line(at), message))
    }

    /// Handles an end tag read at `position`: pops the element and completes its statement.
    fn end(&mut self, position: u64) -> Result<(), ParseError> {
        let Some(element) = self.stack.pop() else {
            let line = self.lines.line(position);
            return Err(error(line, "closing tag without an open element"));
        };
        self.namespaces.truncate(element.ns_len);
        match element.frame {
            Frame::Property(property) if !property.has_object => {
                let lang = match property.datatype {
                    Some(_) => None,
                    None => property.lang.as_deref().map(str::to_owned),
                };
                let object = RawTerm::Literal {
                    value: property.text,
                    datatype: property.datatype,
                    lang,
                };
                let (subject, predicate) = (property.subject, property.predicate);
                self.emit_statement(subject, predicate, object, property.line, property.reify);
            }
            Frame::Collection(collection) => {
                let nil = RawTerm::Iri(RDF_NIL.to_owned());
                match collection.last {
                    Some((cell, line)) => self.emit(cell, RDF_REST, nil, line),
                    None => self.emit_statement(
                        collection.subject,
                        collection.predicate,
                        nil,
                        collection.line,
                        collection.reify,
                    ),
                }
            }
            _ => {}
        }
        Ok(())
    }
}

/// Subject, predicate, line and reification of a property element being started.
/// The statement a property element makes, as a node of its own: `rdf:ID` names it, and
/// Ontologenius' `onto:probability` is said of it.
#[derive(Debug, Clone)]
struct Reification {
    /// The statement's node (the `rdf:ID` IRI, or a fresh blank node).
    node: RawTerm,
    /// `onto:probability`, as written.
    probability: Option<String>,
}

/// Ontologenius' probability of a statement: the predicate kbreg keeps it under.
const ONTOLOGENIUS_PROBABILITY: &str = "ontologenius#probability";
/// How the attribute's expanded name ends, whatever IRI `onto:` was bound to.
const ONTOLOGENIUS_PROBABILITY_SUFFIX: &str = "ontologenius#probability";
const XSD_DOUBLE: &str = "http://www.w3.org/2001/XMLSchema#double";

struct Head {
    /// Subject of the statement.
    subject: RawTerm,
    /// Predicate IRI text.
    predicate: String,
    /// Line of the property element.
    line: u32,
    /// Reification IRI from `rdf:ID`.
    reify: Option<Reification>,
}

/// Where in the unescaped text a reference error is, and what it is, in words.
fn describe_escape_error(e: &EscapeError) -> (usize, String) {
    match e {
        EscapeError::UnrecognizedEntity(range, name) => {
            (range.start, format!("undefined entity `&{name};`"))
        }
        EscapeError::UnterminatedEntity(range) => (
            range.start,
            "`&` that starts no reference (no `;` follows; write `&amp;` for a literal `&`)"
                .to_owned(),
        ),
        EscapeError::InvalidCharRef(cause) => (0, format!("invalid character reference: {cause}")),
    }
}

/// Reads bytes of the (UTF-8) input as text.
fn utf8(bytes: &[u8], line: u32) -> Result<&str, ParseError> {
    std::str::from_utf8(bytes).map_err(|_| error(line, "invalid UTF-8"))
}

/// Offset of the first non-whitespace byte of `raw` (0 when there is none).
fn first_non_space(raw: &str) -> u64 {
    let offset = raw.find(|c: char| !c.is_whitespace()).unwrap_or(0);
    u64::try_from(offset).unwrap_or(0)
}

/// The first few characters of `text`, trimmed, for messages.
fn snippet(text: &str) -> String {
    text.trim().chars().take(40).collect()
}

/// XML line-end normalization: `\r\n` and lone `\r` become `\n`.
fn normalize_line_ends(raw: &str) -> Cow<'_, str> {
    if raw.contains('\r') {
        Cow::Owned(raw.replace("\r\n", "\n").replace('\r', "\n"))
    } else {
        Cow::Borrowed(raw)
    }
}

/// XML attribute-value normalization: literal tabs and line ends become spaces
/// (character references to them are kept, being expanded afterwards).
fn normalize_attribute(raw: &str) -> Cow<'_, str> {
    if raw.contains(['\t', '\n', '\r']) {
        Cow::Owned(raw.replace("\r\n", " ").replace(['\t', '\n', '\r'], " "))
    } else {
        Cow::Borrowed(raw)
    }
}

/// The blank node of an `rdf:nodeID` value, which must be an XML name.
fn blank_label(label: &str, line: u32) -> Result<RawTerm, ParseError> {
    let valid_start = label
        .chars()
        .next()
        .is_some_and(|c| c.is_alphabetic() || c == '_');
    let valid_rest = label
        .chars()
        .all(|c| c.is_alphanumeric() || matches!(c, '_' | '-' | '.' | '\u{b7}'));
    if valid_start && valid_rest {
        Ok(RawTerm::Blank(label.to_owned()))
    } else {
        Err(error(
            line,
            format!("rdf:nodeID {label:?} is not an XML name"),
        ))
    }
}

/// The `(name, value)` pairs of the internal general entity declarations in a DOCTYPE.
/// Parameter entities and external entities are skipped.
fn entity_declarations(doctype: &str) -> Vec<(&str, &str)> {
    let mut declarations = Vec::new();
    let mut rest = doctype;
    while let Some(index) = rest.find("<!") {
        let (_, markup) = rest.split_at(index);
        if let Some(comment) = markup.strip_prefix("<!--") {
            rest = comment
                .find("-->")
                .map_or("", |end| comment.get(end + 3..).unwrap_or(""));
        } else if let Some(declaration) = markup.strip_prefix("<!ENTITY") {
            let (entity, remaining) = entity_declaration(declaration);
            declarations.extend(entity);
            rest = remaining;
        } else {
            rest = markup.get(2..).unwrap_or("");
        }
    }
    declarations
}

/// Parses the text after `<!ENTITY`: returns the declaration when it is an internal
/// general entity, and the text left to scan.
fn entity_declaration(text: &str) -> (Option<(&str, &str)>, &str) {
    let text = text.trim_start();
    if text.starts_with('%') {
        return (None, text);
    }
    let name_end = text.find(char::is_whitespace).unwrap_or(text.len());
    let (name, after) = text.split_at(name_end);
    let after = after.trim_start();
    let Some(quote) = after.chars().next().filter(|c| matches!(c, '"' | '\'')) else {
        return (None, after); // External (SYSTEM / PUBLIC) or malformed.
    };
    let body = after.get(1..).unwrap_or("");
    match body.find(quote) {
        Some(end) if !name.is_empty() => {
            let (value, remaining) = body.split_at(end);
            (Some((name, value)), remaining.get(1..).unwrap_or(""))
        }
        _ => (None, body),
    }
}

/// Whether `iri` starts with a URI scheme followed by `:` (so is absolute).
fn has_scheme(iri: &str) -> bool {
    let Some((scheme, _)) = iri.split_once(':') else {
        return false;
    };
    let mut chars = scheme.chars();
    chars.next().is_some_and(|c| c.is_ascii_alphabetic())
        && chars.all(|c| c.is_ascii_alphanumeric() || matches!(c, '+' | '-' | '.'))
}

/// `iri` without its fragment.
fn strip_fragment(iri: &str) -> &str {
    iri.split_once('#').map_or(iri, |(before, _)| before)
}

/// The IRI of `rdf:ID="id"` under `base`: `<base>#id`.
fn id_iri(base: Option<&str>, id: &str) -> String {
    format!("{}#{id}", base.map_or("", strip_fragment))
}

/// Resolves an IRI reference against the base in scope, by the policy of the module doc.
fn resolve(base: Option<&str>, reference: &str) -> String {
    if has_scheme(reference) {
        return reference.to_owned();
    }
    match base {
        Some(base) if has_scheme(base) => resolve_absolute(base, reference),
        Some(base) if reference.is_empty() || reference.starts_with('#') => {
            format!("{}{reference}", strip_fragment(base))
        }
        _ => reference.to_owned(),
    }
}

/// RFC 3986 resolution of a relative `reference` against an absolute `base`.
fn resolve_absolute(base: &str, reference: &str) -> String {
    let base = strip_fragment(base);
    let Some((scheme, rest)) = base.split_once(':') else {
        return reference.to_owned();
    };
    let (authority, path_and_query) = match rest.strip_prefix("//") {
        Some(after) => {
            let end = after.find(['/', '?']).unwrap_or(after.len());
            let (authority, tail) = after.split_at(end);
            (Some(authority), tail)
        }
        None => (None, rest),
    };
    let path = path_and_query
        .split_once('?')
        .map_or(path_and_query, |(p, _)| p);
    let prefix = match authority {
        Some(authority) => format!("{scheme}://{authority}"),
        None => format!("{scheme}:"),
    };
    if reference.is_empty() {
        return base.to_owned();
    }
    if reference.starts_with("//") {
        return format!("{scheme}:{reference}");
    }
    if reference.starts_with('#') {
        return format!("{base}{reference}");
    }
    if reference.starts_with('?') {
        return format!("{prefix}{path}{reference}");
    }
    let split = reference.find(['?', '#']).unwrap_or(reference.len());
    let (reference_path, tail) = reference.split_at(split);
    let merged = if reference_path.starts_with('/') {
        reference_path.to_owned()
    } else if authority.is_some() && path.is_empty() {
        format!("/{reference_path}")
    } else {
        let directory = path
            .rfind('/')
            .map_or("", |slash| path.get(..=slash).unwrap_or(""));
        format!("{directory}{reference_path}")
    };
    format!("{prefix}{}{tail}", remove_dot_segments(&merged))
}

/// Removes `.` and `..` segments from a path (RFC 3986 section 5.2.4).
fn remove_dot_segments(path: &str) -> String {
    let absolute = path.starts_with('/');
    let segments: Vec<&str> = path.split('/').collect();
    let count = segments.len();
    let mut output: Vec<&str> = Vec::with_capacity(count);
    for (index, segment) in segments.into_iter().enumerate() {
        let last = index + 1 == count;
        match segment {
            "." => {}
            ".." => {
                if output.len() > usize::from(absolute) {
                    output.pop();
                }
            }
            other => {
                output.push(other);
                continue;
            }
        }
        if last {
            output.push("");
        }
    }
    output.join("/")
}

#[cfg(test)]
mod tests {
    use super::*;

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
    fn triples(text: &str) -> Vec<String> {
        match parse(text) {
            Ok(triples) => render(&triples),
            Err(e) => panic!("parse failed at line {}: {}", e.line, e.message),
        }
    }

    /// Wraps `body` in an `rdf:RDF` element with [`HEAD`] and `extra` declarations.
    fn doc(extra: &str, body: &str) -> String {
        format!("<rdf:RDF {HEAD} {extra}>\n{body}\n</rdf:RDF>")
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
                "11 <http://ex.org/other/sub/> <http://ex.org/p> <http://ex.org/other/q>"
                    .to_owned(),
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

    #[test]
    fn resolution_rules() {
        let base = Some("http://a/b/c/d;p?q");
        for (reference, expected) in [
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
        ] {
            assert_eq!(
                resolve(base, reference),
                expected,
                "reference {reference:?}"
            );
        }
        assert_eq!(resolve(Some("http://a"), "g"), "http://a/g");
        assert_eq!(resolve(Some("bedroom"), "#x"), "bedroom#x");
        assert_eq!(resolve(Some("bedroom#frag"), "#x"), "bedroom#x");
        assert_eq!(resolve(Some("bedroom"), "other#x"), "other#x");
        assert_eq!(resolve(Some("bedroom"), "plain"), "plain");
        assert_eq!(resolve(None, "#x"), "#x");
        assert_eq!(id_iri(Some("http://ex.org/o#f"), "i"), "http://ex.org/o#i");
        assert!(!has_scheme("expe_ontologies#32"));
        assert!(!has_scheme("expe_ontologies:x"));
        assert!(has_scheme("file:///x"));
    }

    #[test]
    fn blank_nodes_by_id_and_anonymous() {
        let text = doc(
            "",
            r#"<rdf:Description rdf:nodeID="n1">
  <ex:p rdf:nodeID="n2"/>
</rdf:Description>
<rdf:Description>
  <ex:p><rdf:Description/></ex:p>
</rdf:Description>
<rdf:Description rdf:nodeID="n2"><ex:q>v</ex:q></rdf:Description>"#,
        );
        assert_eq!(
            triples(&text),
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
        let text = doc(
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
</rdf:Description>"#,
        );
        assert_eq!(
            triples(&text),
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
        let text = doc(
            "",
            r#"<rdf:Description rdf:about="http://ex.org/a">
  <ex:p rdf:parseType="Resource">
    <ex:q>v</ex:q>
    <ex:r rdf:resource="http://ex.org/b"/>
  </ex:p>
  <ex:s rdf:parseType="Resource"/>
</rdf:Description>"#,
        );
        assert_eq!(
            triples(&text),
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
        let text = doc(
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
</rdf:Description>"#,
        );
        assert_eq!(
            triples(&text),
            [
                "3 _:1 <owl:members> _:2",
                "4 _:2 <rdf:first> <http://ex.org/A>",
                "5 _:2 <rdf:rest> _:3",
                "5 _:3 <rdf:first> <http://ex.org/B>",
                "6 _:3 <rdf:rest> _:5",
                "6 _:5 <rdf:first> _:4",
                "6 _:4 <rdf:type> <http://ex.org/Thing>",
                "6 _:5 <rdf:rest> <rdf:nil>",
                "8 _:1 <http://ex.org/empty> <rdf:nil>",
                "9 _:1 <http://ex.org/empty2> <rdf:nil>",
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
        assert_eq!(
            triples(&text),
            [
                format!(
                    "3 <http://ex.org/a> <http://ex.org/p> {:?}^^{xml}",
                    r#"<b>bold</b> &amp; <i x="1">it<br/></i>"#
                ),
                format!("4 <http://ex.org/a> <http://ex.org/q> \"\"^^{xml}"),
                format!("5 <http://ex.org/a> <http://ex.org/r> \"t\"^^{xml}"),
            ]
        );
    }

    #[test]
    fn property_attributes_and_inherited_language() {
        let text = doc(
            r#"xml:lang="FR""#,
            r#"<rdf:Description rdf:about="http://ex.org/a" ex:name="n" rdf:type="http://ex.org/T">
  <ex:p ex:inner="i"/>
  <ex:p rdf:resource="http://ex.org/b" ex:more="m" xml:lang="de"/>
  <ex:l>fr</ex:l>
  <ex:l xml:lang="">none</ex:l>
  <ex:l rdf:datatype="http://ex.org/dt">typed</ex:l>
</rdf:Description>"#,
        );
        assert_eq!(
            triples(&text),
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
        let text = doc(
            "",
            r#"<rdf:Seq rdf:about="http://ex.org/s">
  <rdf:li>a</rdf:li>
  <rdf:li rdf:resource="http://ex.org/b"/>
  <rdf:li><rdf:Bag><rdf:li>inner</rdf:li></rdf:Bag></rdf:li>
</rdf:Seq>"#,
        );
        assert_eq!(
            triples(&text),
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
        let text = doc(
            r#"xml:base="http://ex.org/o""#,
            r#"<rdf:Description rdf:about="http://ex.org/a">
  <ex:p rdf:ID="st">v</ex:p>
</rdf:Description>"#,
        );
        assert_eq!(
            triples(&text),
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

        let unclosed = doc("", "<rdf:Description rdf:about=\"a\">\n  <ex:p>v</ex:p>\n")
            .replace("</rdf:RDF>", "");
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
        let cases = [
            // rdf:resource on a literal-only construct.
            (
                r#"<ex:p rdf:resource="http://ex.org/b">text</ex:p>"#,
                "rdf:resource",
            ),
            (
                r#"<ex:p rdf:resource="http://ex.org/b" rdf:datatype="http://ex.org/d"/>"#,
                "rdf:datatype",
            ),
            (
                r#"<ex:p rdf:nodeID="x"><rdf:Description/></ex:p>"#,
                "rdf:nodeID",
            ),
            (r#"<ex:p>text<rdf:Description/></ex:p>"#, "both text"),
            (
                r#"<ex:p><rdf:Description/><rdf:Description/></ex:p>"#,
                "more than one",
            ),
            (
                r#"<ex:p rdf:datatype="http://ex.org/d"><ex:N/></ex:p>"#,
                "rdf:datatype",
            ),
            (
                r#"<ex:p rdf:parseType="Resource" rdf:resource="x"/>"#,
                "parseType",
            ),
            ("stray text", "unexpected text"),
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
        let node_resource = doc("", r#"<rdf:Description rdf:resource="x"/>"#);
        assert_eq!(failure(&node_resource).line, 2);
        let both_ids = doc("", r#"<rdf:Description rdf:about="x" rdf:nodeID="y"/>"#);
        assert_eq!(failure(&both_ids).line, 2);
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
            let triples = parse(&text)
                .unwrap_or_else(|e| panic!("{}:{}: {}", path.display(), e.line, e.message));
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
}
