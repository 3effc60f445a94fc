//! The pre-pass that makes an RDF/XML document, Protégé's or in the Ontologenius dialect, a
//! standard one for oxrdfxml, and says where each of its tags came from.
//!
//! What it changes, and nothing else (each tag is copied as written unless it needs one):
//!
//! * **Undeclared prefixes** are declared on the root element, each as itself: an undeclared
//!   `expe_ontologies:isOnTopOf` is bound as `xmlns:expe_ontologies="expe_ontologies:"`, so
//!   the name reads as the text `expe_ontologies:isOnTopOf`, a dialect name that meets a term
//!   by its local name (see [`crate::vocab`]). `rdf:` undeclared means the RDF namespace. An
//!   unprefixed element name with no default namespace in scope (and `xmlns=""`) gets
//!   [`BARE_NS`], which the reader takes off again: the name stays its bare local name.
//! * **Unprefixed attributes**: the legacy `about`, `ID`, `resource`, `parseType` and `type`
//!   are read as their `rdf:` forms; any other is dropped (it has no namespace, so no RDF
//!   meaning).
//! * **`onto:probability`** on a property element (an attribute whose name expands to
//!   `…ontologenius#probability`) is the probability of that element's statement, not a fact
//!   about its object: it is lifted off the element (kept in [`Element::probability`]) and
//!   the element gets an `rdf:ID` ([`PROBABILITY_ID`]) unless it has one, so that the parser
//!   reifies the statement; the reader then says the probability of that reification.
//! * **Entities**: the DOCTYPE's internal entities are bounded ([`super::entities`]) and every
//!   reference to one is replaced by its text; the DOCTYPE and the XML declaration are
//!   dropped (the text is UTF-8, whatever the declaration says). A reference to no entity is
//!   an error here, with its line.
//! * **A nested `xml:base`** is resolved against the base in scope (oxrdfxml takes it as
//!   written); a relative base is otherwise kept, and references resolve against it as RFC 3986
//!   does (`#x` under `xml:base="bedroom"` is `bedroom#x`).
//! * Text outside the root element is dropped.
//!
//! It also checks that the document is well-formed XML (tags balanced, attributes quoted),
//! reporting a problem with its line, and records every tag: where it ends in the new text
//! (the parser's position after reading it) → its element, with the line the element starts
//! on and its role in the RDF/XML grammar (node or property element, and of what content).

use super::entities::{Entities, escape_into};
use super::lines::{LineIndex, Origins};
use super::raw::ParseError;
use quick_xml::Reader;
use quick_xml::escape::unescape;
use quick_xml::events::{BytesStart, Event};
use std::borrow::Cow;
use std::collections::BTreeSet;
use std::rc::Rc;

/// The RDF namespace.
pub(crate) const RDF_NS: &str = "http://www.w3.org/1999/02/22-rdf-syntax-ns#";
/// The XML namespace (bound to the `xml` prefix by definition).
const XML_NS: &str = "http://www.w3.org/XML/1998/namespace";
/// The namespace of bare element names (no namespace in scope): taken off by the reader.
pub(crate) const BARE_NS: &str = "kbreg:bare#";
/// The start of the `rdf:ID` of a property element whose probability was lifted.
pub(crate) const PROBABILITY_ID: &str = "kbreg-probability-";
/// The prefix the pre-pass writes the RDF attributes it adds with.
const RDF_PREFIX: &str = "kbreg-rdf";
/// `rdf:parseType`.
const RDF_PARSE_TYPE: &str = "http://www.w3.org/1999/02/22-rdf-syntax-ns#parseType";
/// Unprefixed attributes read as their `rdf:` forms.
const LEGACY: &[&str] = &["about", "ID", "resource", "parseType", "type"];

/// A document made standard RDF/XML, with where its tags came from.
#[derive(Debug)]
pub(crate) struct Prepared {
    /// The standard document.
    pub(crate) text: String,
    /// Every element, in document order.
    pub(crate) elements: Vec<Element>,
    /// Every tag (and non-blank text) by the offset in `text` right after it, increasing.
    tags: Vec<(usize, Tag)>,
    /// `(prefix, namespace)` declared by the document, in order.
    pub(crate) prefixes: Vec<(String, String)>,
    /// Offsets of `text` → offsets of the source.
    origins: Origins,
    /// Lines of the source.
    lines: LineIndex,
}

/// An element of the document.
#[derive(Debug)]
pub(crate) struct Element {
    /// Offset of its start tag in the new text.
    pub(crate) start: usize,
    /// The line its start tag starts on in the source.
    pub(crate) line: u32,
    /// Its role in the RDF/XML grammar.
    pub(crate) role: Role,
    /// The `onto:probability` lifted off it (a property element), as written.
    pub(crate) probability: Option<String>,
    /// Its items, for a `parseType="Collection"` property element (indices in `elements`).
    pub(crate) items: Vec<usize>,
}

/// What an element is in the RDF/XML grammar, told by its place (the grammar's striping).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Role {
    /// `rdf:RDF`.
    Root,
    /// A node element; `typed` unless it is an `rdf:Description`.
    Node {
        /// Its name is a class (it yields an `rdf:type` triple).
        typed: bool,
    },
    /// A property element, with what its content is.
    Property(Content),
    /// Inside a parse-type-literal property element: XML, not RDF.
    Literal,
}

/// What a property element's content is (its `rdf:parseType`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Content {
    /// No parse type: a literal, a node element, or nothing.
    Plain,
    /// `parseType="Resource"`: property elements of a blank node.
    Resource,
    /// `parseType="Collection"`: the node elements of a list.
    Collection,
    /// `parseType="Literal"` (or any other value): XML.
    Literal,
}

/// What ends at an offset of the new text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Tag {
    /// The start tag of an element.
    Start(usize),
    /// The end tag of an element.
    End(usize),
    /// The tag of an empty element (both).
    Empty(usize),
    /// Text that is not white space, starting (its first non-space byte) on a line.
    Text(u32),
}

impl Prepared {
    /// What ends at `offset` of the new text.
    pub(crate) fn tag(&self, offset: usize) -> Option<Tag> {
        let i = self.tags.binary_search_by_key(&offset, |t| t.0).ok()?;
        Some(self.tags[i].1)
    }

    /// The source line of what the parser read last when it stands at `offset`: the element's
    /// line when a tag ends there, the line of text that ends there, else the line of the byte.
    pub(crate) fn line_at(&self, offset: usize) -> u32 {
        match self.tag(offset) {
            Some(Tag::Start(e) | Tag::End(e) | Tag::Empty(e)) => self.elements[e].line,
            Some(Tag::Text(line)) => line,
            None => self
                .lines
                .line(self.origins.source(offset.saturating_sub(1))),
        }
    }
}

/// Rewrites `text` (see the module documentation); fails on malformed XML, an unbounded
/// entity or a reference to no entity, naming the line.
pub(crate) fn prepare(text: &str) -> Result<Prepared, ParseError> {
    let source = normalize_line_ends(text);
    Walk::new(&source).run()
}

/// An open element.
struct Open {
    /// Its index in `elements`.
    element: usize,
    /// Length of the namespace stack before its declarations.
    ns_len: usize,
    /// `xml:base` in scope, as the parser will see it.
    base: Option<Rc<str>>,
    /// Its qualified name, for messages.
    name: String,
}

/// An attribute as it will be written: its name and raw (escaped) value.
struct Attribute<'a> {
    key: Cow<'a, str>,
    raw: Cow<'a, str>,
}

/// The walk over the source, writing the new text.
struct Walk<'a> {
    source: &'a str,
    reader: Reader<&'a [u8]>,
    lines: LineIndex,
    out: String,
    /// The source is copied into `out` up to here.
    copied: usize,
    origins: Origins,
    entities: Entities,
    /// Namespace bindings in scope, innermost last (`""` is the default namespace).
    namespaces: Vec<(String, String)>,
    stack: Vec<Open>,
    elements: Vec<Element>,
    tags: Vec<(usize, Tag)>,
    prefixes: Vec<(String, String)>,
    /// Prefixes used where no declaration was in scope.
    undeclared: BTreeSet<String>,
    /// A bare element name was used with no default namespace in scope.
    bare: bool,
    /// Where the root's declarations go: right after its name in `out`.
    root_declarations: Option<usize>,
    /// Probabilities lifted so far.
    lifted: usize,
}

impl<'a> Walk<'a> {
    fn new(source: &'a str) -> Self {
        Self {
            source,
            reader: Reader::from_str(source),
            lines: LineIndex::new(source),
            out: String::with_capacity(source.len() + 256),
            copied: 0,
            origins: Origins::default(),
            entities: Entities::default(),
            namespaces: Vec::new(),
            stack: Vec::new(),
            elements: Vec::new(),
            tags: Vec::new(),
            prefixes: Vec::new(),
            undeclared: BTreeSet::new(),
            bare: false,
            root_declarations: None,
            lifted: 0,
        }
    }

    fn run(mut self) -> Result<Prepared, ParseError> {
        loop {
            let at = offset(self.reader.buffer_position());
            let event = self.reader.read_event().map_err(|e| {
                let line = self.lines.line(offset(self.reader.error_position()));
                error(line, format!("malformed XML: {e}"))
            })?;
            let end = offset(self.reader.buffer_position());
            match event {
                Event::Start(tag) => self.start(&tag, at, end, false)?,
                Event::Empty(tag) => self.start(&tag, at, end, true)?,
                Event::End(_) => self.end(at, end)?,
                Event::Text(text) => {
                    let raw = utf8(&text, self.lines.line(at))?;
                    self.text(raw, at, end, false)?;
                }
                Event::CData(data) => {
                    let raw = utf8(&data, self.lines.line(at))?;
                    self.text(raw, at, end, true)?;
                }
                Event::DocType(doctype) => {
                    let line = self.lines.line(at);
                    let raw = utf8(&doctype, line)?;
                    self.entities.declare(raw).map_err(|m| error(line, m))?;
                    self.replace(at, end, "");
                }
                // the text is UTF-8, whatever the declaration says; comments and processing
                // instructions mean nothing in RDF, and would cut a literal's text in two
                Event::Decl(_) | Event::PI(_) | Event::Comment(_) => self.replace(at, end, ""),
                Event::Eof => break,
            }
        }
        if let Some(open) = self.stack.last() {
            let line = self.elements[open.element].line;
            return Err(error(
                line,
                format!(
                    "element <{}> opened on line {line} is never closed (unexpected end of input)",
                    open.name
                ),
            ));
        }
        self.keep_to(self.source.len());
        self.declare_on_root();
        Ok(Prepared {
            text: self.out,
            elements: self.elements,
            tags: self.tags,
            prefixes: self.prefixes,
            origins: self.origins,
            lines: self.lines,
        })
    }

    /// Copies the source up to `end` into the new text as it is.
    fn keep_to(&mut self, end: usize) {
        if end > self.copied {
            self.origins.segment(self.out.len(), self.copied, true);
            self.out.push_str(&self.source[self.copied..end]);
            self.copied = end;
        }
    }

    /// Writes `with` in place of the source's `start..end`.
    fn replace(&mut self, start: usize, end: usize, with: &str) {
        self.keep_to(start);
        self.origins.segment(self.out.len(), start, false);
        self.out.push_str(with);
        self.copied = end;
    }

    /// The offset in the new text of the source offset `at` (not copied yet).
    fn out_offset(&self, at: usize) -> usize {
        self.out.len() + (at - self.copied)
    }

    /// The namespace bound to `prefix` in scope (`""`: the default namespace).
    fn namespace(&self, prefix: &str) -> Option<&str> {
        self.namespaces
            .iter()
            .rev()
            .find(|(p, _)| p == prefix)
            .map(|(_, ns)| ns.as_str())
    }

    /// The expansion of a qualified name, noting a prefix used undeclared (`element`: an
    /// unprefixed name takes the default namespace, or is bare).
    fn expand(&mut self, qname: &str, element: bool) -> String {
        match qname.split_once(':') {
            Some((prefix, local)) => match self.namespace(prefix) {
                Some(ns) => format!("{ns}{local}"),
                None if prefix == "xml" => format!("{XML_NS}{local}"),
                None if prefix == "rdf" => {
                    self.undeclared.insert(prefix.to_owned());
                    format!("{RDF_NS}{local}")
                }
                None => {
                    self.undeclared.insert(prefix.to_owned());
                    qname.to_owned()
                }
            },
            None if element => match self.namespace("") {
                Some(ns) => format!("{ns}{qname}"),
                None => {
                    self.bare = true;
                    qname.to_owned()
                }
            },
            None => qname.to_owned(),
        }
    }

    /// The role of a new element named `iri` with parse type `parse_type`, by its parent's.
    fn role(&self, iri: &str, parse_type: Option<&str>) -> Role {
        let node = Role::Node {
            typed: iri != format!("{RDF_NS}Description"),
        };
        let property = Role::Property(match parse_type {
            None => Content::Plain,
            Some("Resource") => Content::Resource,
            Some("Collection") => Content::Collection,
            Some(_) => Content::Literal,
        });
        match self.stack.last().map(|o| self.elements[o.element].role) {
            None if iri == format!("{RDF_NS}RDF") => Role::Root,
            None | Some(Role::Root | Role::Property(Content::Plain | Content::Collection)) => node,
            Some(Role::Node { .. } | Role::Property(Content::Resource)) => property,
            Some(Role::Property(Content::Literal) | Role::Literal) => Role::Literal,
        }
    }

    /// A start tag (or an empty-element tag) at `at..end`.
    fn start(
        &mut self,
        tag: &BytesStart<'_>,
        at: usize,
        end: usize,
        empty: bool,
    ) -> Result<(), ParseError> {
        let line = self.lines.line(at);
        let name = utf8(tag.name().into_inner(), line)?;
        let ns_len = self.namespaces.len();
        let in_literal = self.stack.last().is_some_and(|o| {
            matches!(
                self.elements[o.element].role,
                Role::Literal | Role::Property(Content::Literal)
            )
        });
        let (attributes, mut rewrite) = self.attributes(tag, line, in_literal)?;
        let mut base = self.stack.last().and_then(|o| o.base.clone());
        let mut probability = None;
        let (role, attributes) = if in_literal {
            (Role::Literal, attributes)
        } else {
            let iri = self.expand(name, true);
            let mut parse_type = None;
            let mut has_id = false;
            // each attribute with its expanded name (`None`: a namespace declaration)
            let mut named = Vec::with_capacity(attributes.len());
            for mut a in attributes {
                if a.key == "xmlns" || a.key.starts_with("xmlns:") {
                    named.push((a, None));
                    continue;
                }
                let expanded = if a.key.contains(':') {
                    self.expand(&a.key, false)
                } else if LEGACY.contains(&&*a.key) {
                    let expanded = format!("{RDF_NS}{}", a.key);
                    a.key = format!("{RDF_PREFIX}:{}", a.key).into();
                    rewrite = true;
                    expanded
                } else {
                    rewrite = true; // no namespace, so no RDF meaning: dropped
                    continue;
                };
                match expanded.strip_prefix(RDF_NS) {
                    Some("parseType") => parse_type = Some(unescape_value(&a.raw, line)?),
                    Some("ID") => has_id = true,
                    _ => {}
                }
                if expanded == format!("{XML_NS}base") {
                    let value = unescape_value(&a.raw, line)?;
                    let resolved = match &base {
                        Some(outer) => resolve(outer, &value),
                        None => value.clone(),
                    };
                    if resolved != value {
                        let mut raw = String::new();
                        escape_into(&resolved, &mut raw);
                        a.raw = raw.into();
                        rewrite = true;
                    }
                    base = Some(resolved.into());
                }
                named.push((a, Some(expanded)));
            }
            let role = self.role(&iri, parse_type.as_deref());
            let names: Vec<&str> = named.iter().filter_map(|(_, e)| e.as_deref()).collect();
            check_attributes(role, &names).map_err(|m| error(line, m))?;
            let mut kept = Vec::with_capacity(named.len());
            for (mut a, expanded) in named {
                if role == Role::Property(Content::Literal)
                    && expanded.as_deref() == Some(RDF_PARSE_TYPE)
                {
                    // oxrdfxml makes no triple of another parse type, and refuses an empty
                    // literal: both are parse-type literals, the empty one an empty XML value
                    if empty {
                        a.key = format!("{RDF_PREFIX}:datatype").into();
                        a.raw = format!("{RDF_NS}XMLLiteral").into();
                    } else {
                        a.raw = "Literal".into();
                    }
                    rewrite = true;
                }
                let lift = matches!(role, Role::Property(_))
                    && probability.is_none()
                    && expanded
                        .as_deref()
                        .is_some_and(|e| e.ends_with("ontologenius#probability"));
                if lift {
                    probability = Some(unescape_value(&a.raw, line)?);
                    rewrite = true;
                } else {
                    kept.push(a);
                }
            }
            if probability.is_some() && !has_id {
                kept.push(Attribute {
                    key: format!("{RDF_PREFIX}:ID").into(),
                    raw: format!("{PROBABILITY_ID}{}", self.lifted).into(),
                });
                self.lifted += 1;
            }
            (role, kept)
        };
        let element = self.elements.len();
        self.elements.push(Element {
            start: self.out_offset(at),
            line,
            role,
            probability,
            items: Vec::new(),
        });
        if let Some(parent) = self.stack.last()
            && self.elements[parent.element].role == Role::Property(Content::Collection)
        {
            let parent = parent.element;
            self.elements[parent].items.push(element);
        }
        if self.stack.is_empty() && self.root_declarations.is_none() {
            self.root_declarations = Some(self.out_offset(at) + 1 + name.len());
        }
        if rewrite {
            let written = write_tag(name, &attributes, empty);
            self.replace(at, end, &written);
        }
        let after = self.out_offset(end);
        let kind = if empty {
            Tag::Empty(element)
        } else {
            Tag::Start(element)
        };
        self.tags.push((after, kind));
        if empty {
            self.namespaces.truncate(ns_len);
        } else {
            self.stack.push(Open {
                element,
                ns_len,
                base,
                name: name.to_owned(),
            });
        }
        Ok(())
    }

    /// The attributes of a tag, their values' entity references replaced; namespace
    /// declarations are bound on the way. Also says whether the tag must be written anew.
    fn attributes<'t>(
        &mut self,
        tag: &'t BytesStart<'_>,
        line: u32,
        in_literal: bool,
    ) -> Result<(Vec<Attribute<'t>>, bool), ParseError> {
        let mut out = Vec::new();
        let mut rewrite = false;
        for attribute in tag.attributes() {
            let attribute =
                attribute.map_err(|e| error(line, format!("malformed XML attribute: {e}")))?;
            let key = utf8(attribute.key.into_inner(), line)?;
            let raw = match attribute.value {
                Cow::Borrowed(bytes) => Cow::Borrowed(utf8(bytes, line)?),
                Cow::Owned(bytes) => Cow::Owned(utf8(&bytes, line)?.to_owned()),
            };
            let normalized = normalize_attribute(raw);
            rewrite |= matches!(normalized, Cow::Owned(_));
            let mut raw = match self.entities.substitute(&normalized) {
                Ok(Some(substituted)) => {
                    rewrite = true;
                    Cow::Owned(substituted)
                }
                Ok(None) => normalized,
                Err((_, message)) => {
                    return Err(error(line, format!("{message} in attribute {key}")));
                }
            };
            if !in_literal && (key == "xmlns" || key.starts_with("xmlns:")) {
                let prefix = key.strip_prefix("xmlns:").unwrap_or("");
                let mut value = unescape_value(&raw, line)?;
                if value.is_empty() {
                    // an unbound namespace: names under it stay as written
                    value = if prefix.is_empty() {
                        BARE_NS.to_owned()
                    } else {
                        format!("{prefix}:")
                    };
                    raw = Cow::Owned(value.clone());
                    rewrite = true;
                }
                if !prefix.is_empty() {
                    self.prefixes.push((prefix.to_owned(), value.clone()));
                }
                self.namespaces.push((prefix.to_owned(), value));
            }
            out.push(Attribute {
                key: Cow::Borrowed(key),
                raw,
            });
        }
        Ok((out, rewrite))
    }

    /// Text content (or a CDATA section, written as text) at `at..end`: entity references
    /// replaced; dropped outside the root.
    fn text(&mut self, raw: &str, at: usize, end: usize, cdata: bool) -> Result<(), ParseError> {
        if self.stack.is_empty() {
            if cdata || !raw.trim().is_empty() {
                self.replace(at, end, "");
            }
            return Ok(());
        }
        let start = self.out_offset(at);
        let content = if cdata { at + "<![CDATA[".len() } else { at };
        if cdata {
            let mut escaped = String::with_capacity(raw.len());
            escape_into(raw, &mut escaped);
            self.replace(at, end, &escaped);
        } else {
            match self.entities.substitute(raw) {
                Ok(Some(substituted)) => self.replace(at, end, &substituted),
                Ok(None) => {}
                Err((offset, message)) => {
                    return Err(error(self.lines.line(content + offset), message));
                }
            }
        }
        // the parser reads text up to the next tag as one: what a dropped comment or a
        // CDATA section joined to the text before it continues it
        let after = self.out_offset(end);
        if let Some((offset, Tag::Text(_))) = self.tags.last_mut()
            && *offset == start
        {
            *offset = after;
        } else if let Some(first) = raw.find(|c: char| !c.is_whitespace()) {
            let line = self.lines.line(content + first);
            self.tags.push((after, Tag::Text(line)));
        }
        Ok(())
    }

    /// An end tag at `at..end`.
    fn end(&mut self, at: usize, end: usize) -> Result<(), ParseError> {
        let Some(open) = self.stack.pop() else {
            return Err(error(
                self.lines.line(at),
                "closing tag without an open element",
            ));
        };
        self.namespaces.truncate(open.ns_len);
        let after = self.out_offset(end);
        self.tags.push((after, Tag::End(open.element)));
        Ok(())
    }

    /// Declares on the root element the prefixes used undeclared and [`BARE_NS`] as needed,
    /// moving every later offset.
    fn declare_on_root(&mut self) {
        let Some(at) = self.root_declarations else {
            return;
        };
        let mut declarations = String::new();
        for prefix in &self.undeclared {
            let ns = if prefix == "rdf" {
                RDF_NS.to_owned()
            } else {
                format!("{prefix}:")
            };
            declarations.push_str(&format!(" xmlns:{prefix}=\""));
            escape_into(&ns, &mut declarations);
            declarations.push('"');
        }
        if self.bare {
            declarations.push_str(&format!(" xmlns=\"{BARE_NS}\""));
        }
        if declarations.is_empty() {
            return;
        }
        let len = declarations.len();
        self.out.insert_str(at, &declarations);
        self.origins.insert(at, len);
        for (offset, _) in &mut self.tags {
            if *offset > at {
                *offset += len;
            }
        }
        for e in &mut self.elements {
            if e.start > at {
                e.start += len;
            }
        }
    }
}

/// The combinations of RDF attributes RDF/XML forbids on an element of `role` (`names`: its
/// attributes' expanded names), which oxrdfxml would read by ignoring one of them.
fn check_attributes(role: Role, names: &[&str]) -> Result<(), String> {
    let has = |local: &str| names.iter().any(|n| n.strip_prefix(RDF_NS) == Some(local));
    let properties = names.iter().any(|n| {
        !n.starts_with(XML_NS)
            && !n.ends_with("ontologenius#probability")
            && !matches!(
                n.strip_prefix(RDF_NS),
                Some("about" | "ID" | "nodeID" | "resource" | "datatype" | "parseType")
            )
    });
    match role {
        Role::Node { .. } | Role::Root => {
            for local in ["resource", "datatype", "parseType"] {
                if has(local) {
                    return Err(format!("rdf:{local} is not allowed on a node element"));
                }
            }
        }
        Role::Property(content) => {
            let object = if has("resource") {
                Some("rdf:resource")
            } else if has("nodeID") {
                Some("rdf:nodeID")
            } else if properties {
                Some("property attributes")
            } else {
                None
            };
            match (content, object) {
                (Content::Plain, Some(why)) if has("datatype") => {
                    return Err(format!(
                        "rdf:datatype applies to literals only and cannot be combined with {why}"
                    ));
                }
                (Content::Plain, _) => {}
                (_, Some(why)) => {
                    return Err(format!("rdf:parseType cannot be combined with {why}"));
                }
                (_, None) if has("datatype") => {
                    return Err("rdf:parseType cannot be combined with rdf:datatype".to_owned());
                }
                (_, None) => {}
            }
        }
        Role::Literal => {}
    }
    Ok(())
}

/// `reference` resolved against `base`, as oxrdfxml resolves references in lenient mode
/// (RFC 3986, a relative base taken as it is).
fn resolve(base: &str, reference: &str) -> String {
    oxiri::Iri::parse_unchecked(base)
        .resolve_unchecked(reference)
        .into_inner()
}

/// A tag written anew: its name, attributes and end; [`RDF_PREFIX`] is declared on the tag
/// that uses it (so that it is in scope nowhere else, not even in an XML literal's content).
fn write_tag(name: &str, attributes: &[Attribute<'_>], empty: bool) -> String {
    let mut tag = String::with_capacity(64);
    tag.push('<');
    tag.push_str(name);
    for a in attributes {
        tag.push(' ');
        tag.push_str(&a.key);
        tag.push_str("=\"");
        tag.push_str(&a.raw.replace('"', "&quot;"));
        tag.push('"');
    }
    if attributes.iter().any(|a| {
        a.key
            .strip_prefix(RDF_PREFIX)
            .is_some_and(|k| k.starts_with(':'))
    }) {
        tag.push_str(&format!(" xmlns:{RDF_PREFIX}=\"{RDF_NS}\""));
    }
    tag.push_str(if empty { "/>" } else { ">" });
    tag
}

/// An attribute's raw value with its (predefined) references and character references read.
fn unescape_value(raw: &str, line: u32) -> Result<String, ParseError> {
    unescape(raw)
        .map(Cow::into_owned)
        .map_err(|e| error(line, super::entities::describe_escape_error(&e).1))
}

/// A byte position of the reader as an offset.
fn offset(position: u64) -> usize {
    usize::try_from(position).unwrap_or(usize::MAX)
}

fn error(line: u32, message: impl Into<String>) -> ParseError {
    ParseError {
        line,
        message: message.into(),
    }
}

/// Reads bytes of the (UTF-8) input as text.
fn utf8(bytes: &[u8], line: u32) -> Result<&str, ParseError> {
    std::str::from_utf8(bytes).map_err(|_| error(line, "invalid UTF-8"))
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
/// (character references to them are kept, being read afterwards).
fn normalize_attribute(raw: Cow<'_, str>) -> Cow<'_, str> {
    if raw.contains(['\t', '\n', '\r']) {
        Cow::Owned(raw.replace(['\t', '\n', '\r'], " "))
    } else {
        raw
    }
}
