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
//!   about its object: it is lifted off the element (kept in [`Prepared::probabilities`]) and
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
//! (the parser's position after reading it) → the line its element starts on. Each element's
//! role in the RDF/XML grammar ([`super::xml_grammar`]) says which attributes it may carry.

use super::entities::{Entities, escape_into};
use super::raw::ParseError;
use super::rewrite::{LineIndex, Origins, Rewrite};
use super::xml_grammar::{Content, Kind, RDF_NS, Role, XML_NS, check_attributes};
use quick_xml::Reader;
use quick_xml::escape::unescape;
use quick_xml::events::{BytesStart, Event};
use rustc_hash::FxHashMap;
use std::borrow::Cow;
use std::collections::BTreeSet;
use std::rc::Rc;

/// The namespace of bare element names (no namespace in scope): taken off by the reader.
pub(crate) const BARE_NS: &str = "kbreg:bare#";
/// The start of the `rdf:ID` of a property element whose probability was lifted.
pub(crate) const PROBABILITY_ID: &str = "kbreg-probability-";
/// The prefix the pre-pass writes the RDF attributes it adds with.
const RDF_PREFIX: &str = "kbreg-rdf";
/// Unprefixed attributes read as their `rdf:` forms.
const LEGACY: &[&str] = &["about", "ID", "resource", "parseType", "type"];

/// A document made standard RDF/XML, with the lines its tags came from.
#[derive(Debug)]
pub(crate) struct Prepared {
    /// The standard document.
    pub(crate) text: String,
    /// The probabilities lifted off property elements, by the `rdf:ID` of the statement's
    /// reification (the element's own, or one made with [`PROBABILITY_ID`]).
    pub(crate) probabilities: FxHashMap<String, String>,
    /// Every tag (and non-blank text) by the offset in `text` right after it, increasing,
    /// with the source line it starts on.
    tags: Vec<(usize, u32)>,
    /// `(prefix, namespace)` declared by the document, in order.
    pub(crate) prefixes: Vec<(String, String)>,
    /// Offsets of `text` → offsets of the source.
    origins: Origins,
    /// Lines of the source.
    lines: LineIndex,
}

impl Prepared {
    /// The source line of what the parser read last when it stands at `offset`: the line the
    /// tag or text that ends there starts on, else the line of the byte before.
    pub(crate) fn line_at(&self, offset: usize) -> u32 {
        match self.tags.binary_search_by_key(&offset, |t| t.0) {
            Ok(i) => self.tags[i].1,
            Err(_) => self
                .lines
                .line(self.origins.source(offset.saturating_sub(1))),
        }
    }
}

/// Rewrites `text` (see the module documentation); fails on malformed XML, an unbounded
/// entity or a reference to no entity, naming the line.
pub(crate) fn prepare(text: &str) -> Result<Prepared, ParseError> {
    // a byte order mark is no part of the document
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let source = normalize_line_ends(text);
    Walk::new(&source).run()
}

/// An open element.
struct Open {
    /// Its role in the RDF/XML grammar.
    role: Role,
    /// The line its start tag starts on.
    line: u32,
    /// Length of the namespace stack before its declarations.
    ns_len: usize,
    /// `xml:base` in scope, as the parser will see it.
    base: Option<Rc<str>>,
    /// Where its qualified name is in the source, for messages.
    name: (usize, usize),
}

/// An attribute as it will be written: its name and raw (escaped) value.
struct Attribute<'a> {
    key: Cow<'a, str>,
    raw: Cow<'a, str>,
}

/// An RDF element's attributes with what each is.
struct Named<'t> {
    list: Vec<(Attribute<'t>, Kind)>,
    /// Its `rdf:parseType`.
    parse_type: Option<String>,
    /// The tag must be written anew.
    rewrite: bool,
}

/// A name's prefix that no declaration in scope binds (`rdf:` undeclared still means RDF).
enum Unbound<'q> {
    Prefix(&'q str),
    /// An element name without prefix or default namespace.
    Bare,
}

/// The walk over the source, writing the new text.
struct Walk<'a> {
    source: &'a str,
    reader: Reader<&'a [u8]>,
    lines: LineIndex,
    out: Rewrite<'a>,
    entities: Entities,
    /// Namespace bindings in scope, innermost last (`""` is the default namespace).
    namespaces: Vec<(String, String)>,
    stack: Vec<Open>,
    tags: Vec<(usize, u32)>,
    probabilities: FxHashMap<String, String>,
    prefixes: Vec<(String, String)>,
    /// Prefixes used where no declaration was in scope.
    undeclared: BTreeSet<String>,
    /// A bare element name was used with no default namespace in scope.
    bare: bool,
    /// Where the root's declarations go: right after its name in `out`.
    root_declarations: Option<usize>,
    /// Where the last non-blank text ends in the new text.
    text_end: Option<usize>,
}

impl<'a> Walk<'a> {
    fn new(source: &'a str) -> Self {
        Self {
            source,
            reader: Reader::from_str(source),
            lines: LineIndex::new(source),
            out: Rewrite::new(source),
            entities: Entities::default(),
            namespaces: Vec::new(),
            stack: Vec::new(),
            tags: Vec::new(),
            probabilities: FxHashMap::default(),
            prefixes: Vec::new(),
            undeclared: BTreeSet::new(),
            bare: false,
            root_declarations: None,
            text_end: None,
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
                    self.out.replace(at, end, "");
                }
                // the text is UTF-8, whatever the declaration says; comments and processing
                // instructions mean nothing in RDF, and would cut a literal's text in two
                Event::Decl(_) | Event::PI(_) | Event::Comment(_) => self.out.replace(at, end, ""),
                Event::Eof => break,
            }
        }
        if let Some(open) = self.stack.last() {
            let line = open.line;
            let name = &self.source[open.name.0..open.name.1];
            return Err(error(
                line,
                format!(
                    "element <{name}> opened on line {line} is never closed (unexpected end of input)"
                ),
            ));
        }
        let declarations = self.root_declarations();
        let at = self.root_declarations.unwrap_or(0);
        let (text, origins) = self.out.finish(at, &declarations);
        Ok(Prepared {
            text,
            probabilities: self.probabilities,
            tags: self.tags,
            prefixes: self.prefixes,
            origins,
            lines: self.lines,
        })
    }

    /// The namespace of a qualified name in scope, its local part, and the prefix it uses
    /// unbound (`element`: an unprefixed name takes the default namespace, or is bare).
    fn resolve<'q>(
        &self,
        qname: &'q str,
        element: bool,
    ) -> (Option<&str>, &'q str, Option<Unbound<'q>>) {
        let bound = |prefix: &str| {
            self.namespaces
                .iter()
                .rev()
                .find(|(p, _)| p == prefix)
                .map(|(_, ns)| ns.as_str())
        };
        match qname.split_once(':') {
            Some((prefix, local)) => match bound(prefix) {
                Some(ns) => (Some(ns), local, None),
                None if prefix == "xml" => (Some(XML_NS), local, None),
                None if prefix == "rdf" => (Some(RDF_NS), local, Some(Unbound::Prefix(prefix))),
                None => (None, qname, Some(Unbound::Prefix(prefix))),
            },
            None if element => match bound("") {
                Some(ns) => (Some(ns), qname, None),
                None => (None, qname, Some(Unbound::Bare)),
            },
            None => (None, qname, None),
        }
    }

    /// Notes a name used unbound, to declare it on the root.
    fn note(&mut self, unbound: Option<Unbound<'_>>) {
        match unbound {
            Some(Unbound::Prefix(p)) if !self.undeclared.contains(p) => {
                self.undeclared.insert(p.to_owned());
            }
            Some(Unbound::Bare) => self.bare = true,
            _ => {}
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
        if self.stack.len() >= MAX_DEPTH {
            return Err(error(
                line,
                format!("elements nested deeper than {MAX_DEPTH} levels: refused unread"),
            ));
        }
        let name = utf8(tag.name().into_inner(), line)?;
        let ns_len = self.namespaces.len();
        let parent = self.stack.last().map(|o| o.role);
        let in_literal = parent.is_some_and(Role::holds_xml);
        let (attributes, rewritten) = self.attributes(tag, line, in_literal)?;
        let mut base = self.stack.last().and_then(|o| o.base.clone());
        let (role, (attributes, rewrite)) = if in_literal {
            (Role::Literal, (attributes, rewritten))
        } else {
            let mut named = self.name_attributes(attributes, &mut base, line)?;
            named.rewrite |= rewritten;
            let (ns, local, unbound) = self.resolve(name, true);
            let role = Role::of(parent, (ns, local), named.parse_type.as_deref());
            self.note(unbound);
            check_attributes(role, |kind| named.list.iter().any(|(_, k)| *k == kind))
                .map_err(|m| error(line, m))?;
            (role, self.settle(role, named, empty, line)?)
        };
        if self.stack.is_empty() && self.root_declarations.is_none() {
            self.root_declarations = Some(self.out.offset(at) + 1 + name.len());
        }
        if rewrite {
            self.out
                .replace_with(at, end, |out| write_tag(name, &attributes, empty, out));
        }
        self.tags.push((self.out.offset(end), line));
        if empty {
            self.namespaces.truncate(ns_len);
        } else {
            self.stack.push(Open {
                role,
                line,
                ns_len,
                base,
                name: (at + 1, at + 1 + name.len()),
            });
        }
        Ok(())
    }

    /// What each attribute of an RDF element is: legacy unprefixed ones renamed, other
    /// unprefixed ones dropped, a nested `xml:base` resolved (and `base`, the one in scope,
    /// updated).
    fn name_attributes<'t>(
        &mut self,
        attributes: Vec<Attribute<'t>>,
        base: &mut Option<Rc<str>>,
        line: u32,
    ) -> Result<Named<'t>, ParseError> {
        let mut named = Named {
            list: Vec::with_capacity(attributes.len()),
            parse_type: None,
            rewrite: false,
        };
        for mut a in attributes {
            let kind = if a.key == "xmlns" || a.key.starts_with("xmlns:") {
                Kind::Declaration
            } else if a.key.contains(':') {
                let (ns, local, unbound) = self.resolve(&a.key, false);
                let kind = Kind::of(ns, local);
                self.note(unbound);
                kind
            } else if LEGACY.contains(&&*a.key) {
                let kind = Kind::of(Some(RDF_NS), &a.key);
                a.key = format!("{RDF_PREFIX}:{}", a.key).into();
                named.rewrite = true;
                kind
            } else {
                named.rewrite = true; // no namespace, so no RDF meaning: dropped
                continue;
            };
            match kind {
                Kind::Syntax("parseType") => {
                    named.parse_type = Some(unescape_value(&a.raw, line)?);
                }
                Kind::Base => {
                    let value = unescape_value(&a.raw, line)?;
                    let resolved = base
                        .as_deref()
                        .map_or_else(|| value.clone(), |b| resolve_iri(b, &value));
                    if resolved != value {
                        let mut raw = String::new();
                        escape_into(&resolved, &mut raw);
                        a.raw = raw.into();
                        named.rewrite = true;
                    }
                    *base = Some(resolved.into());
                }
                _ => {}
            }
            named.list.push((a, kind));
        }
        Ok(named)
    }

    /// The attributes an RDF element of `role` is written with, and whether the tag must be
    /// written anew: a parse-type literal's type made one oxrdfxml reads, the first
    /// `onto:probability` of a property element lifted into [`Prepared::probabilities`]
    /// (with an `rdf:ID` to reify its statement when it has none).
    fn settle<'t>(
        &mut self,
        role: Role,
        named: Named<'t>,
        empty: bool,
        line: u32,
    ) -> Result<(Vec<Attribute<'t>>, bool), ParseError> {
        let mut attributes = Vec::with_capacity(named.list.len() + 1);
        let mut rewrite = named.rewrite;
        let (mut id, mut probability) = (None, None);
        for (mut a, kind) in named.list {
            if role == Role::Property(Content::Literal) && kind == Kind::Syntax("parseType") {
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
            if kind == Kind::Syntax("ID") {
                id = Some(unescape_value(&a.raw, line)?);
            }
            let lift = matches!(role, Role::Property(_))
                && kind == Kind::Probability
                && probability.is_none();
            if lift {
                probability = Some(unescape_value(&a.raw, line)?);
                rewrite = true;
            } else {
                attributes.push(a);
            }
        }
        let Some(probability) = probability else {
            return Ok((attributes, rewrite));
        };
        let id = id.unwrap_or_else(|| {
            let made = format!("{PROBABILITY_ID}{}", self.probabilities.len());
            attributes.push(Attribute {
                key: format!("{RDF_PREFIX}:ID").into(),
                raw: made.clone().into(),
            });
            made
        });
        self.probabilities.insert(id, probability);
        Ok((attributes, rewrite))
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
        // oxrdfxml checks that no attribute is repeated, with the line of the tag
        let mut attributes = tag.attributes();
        attributes.with_checks(false);
        for attribute in attributes {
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
                self.out.replace(at, end, "");
            }
            return Ok(());
        }
        let start = self.out.offset(at);
        let content = if cdata { at + "<![CDATA[".len() } else { at };
        if cdata {
            let mut escaped = String::with_capacity(raw.len());
            escape_into(raw, &mut escaped);
            self.out.replace(at, end, &escaped);
        } else {
            match self.entities.substitute(raw) {
                Ok(Some(substituted)) => self.out.replace(at, end, &substituted),
                Ok(None) => {}
                Err((offset, message)) => {
                    return Err(error(self.lines.line(content + offset), message));
                }
            }
        }
        // the parser reads text up to the next tag as one: what a dropped comment or a
        // CDATA section joined to the text before it continues it
        let after = self.out.offset(end);
        if let Some((offset, _)) = self.tags.last_mut()
            && self.text_end == Some(start)
        {
            *offset = after;
            self.text_end = Some(after);
        } else if let Some(first) = raw.find(|c: char| !c.is_whitespace()) {
            self.tags.push((after, self.lines.line(content + first)));
            self.text_end = Some(after);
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
        self.tags.push((self.out.offset(end), open.line));
        Ok(())
    }

    /// The declarations to put on the root element: the prefixes used undeclared and
    /// [`BARE_NS`] as needed. Every tag after them moves by their length.
    fn root_declarations(&mut self) -> String {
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
        let at = self.root_declarations.unwrap_or(0);
        for (offset, _) in self.tags.iter_mut().filter(|(offset, _)| *offset > at) {
            *offset += declarations.len();
        }
        declarations
    }
}

/// `reference` resolved against `base`, as oxrdfxml resolves references in lenient mode
/// (RFC 3986, a relative base taken as it is).
fn resolve_iri(base: &str, reference: &str) -> String {
    oxiri::Iri::parse_unchecked(base)
        .resolve_unchecked(reference)
        .into_inner()
}

/// A tag written anew at the end of `out`: its name, attributes and end; [`RDF_PREFIX`] is
/// declared on the tag that uses it (so that it is in scope nowhere else, not even in an XML
/// literal's content).
fn write_tag(name: &str, attributes: &[Attribute<'_>], empty: bool, out: &mut String) {
    out.push('<');
    out.push_str(name);
    for a in attributes {
        out.push(' ');
        out.push_str(&a.key);
        out.push_str("=\"");
        if a.raw.contains('"') {
            out.push_str(&a.raw.replace('"', "&quot;"));
        } else {
            out.push_str(&a.raw);
        }
        out.push('"');
    }
    if attributes.iter().any(|a| {
        a.key
            .strip_prefix(RDF_PREFIX)
            .is_some_and(|k| k.starts_with(':'))
    }) {
        out.push_str(" xmlns:");
        out.push_str(RDF_PREFIX);
        out.push_str("=\"");
        out.push_str(RDF_NS);
        out.push('"');
    }
    out.push_str(if empty { "/>" } else { ">" });
}

/// An attribute's raw value with its (predefined) references and character references read.
fn unescape_value(raw: &str, line: u32) -> Result<String, ParseError> {
    unescape(raw)
        .map(Cow::into_owned)
        .map_err(|e| error(line, super::entities::describe_escape_error(&e)))
}

/// A byte position of the reader as an offset.
fn offset(position: u64) -> usize {
    usize::try_from(position).unwrap_or(usize::MAX)
}

/// The deepest nesting of elements a document may have: real ontologies stay under twenty,
/// and the work on a document grows with its depth times its length.
pub(crate) const MAX_DEPTH: usize = 1000;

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
    if !raw.contains('\r') {
        return Cow::Borrowed(raw);
    }
    let mut out = String::with_capacity(raw.len());
    let mut rest = raw;
    while let Some(cr) = rest.find('\r') {
        out.push_str(&rest[..cr]);
        out.push('\n');
        rest = &rest[cr + 1..];
        rest = rest.strip_prefix('\n').unwrap_or(rest);
    }
    out.push_str(rest);
    Cow::Owned(out)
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
