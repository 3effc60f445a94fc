//! The one grammar of kbreg's English: what the realiser says ([`crate::reg`]'s texts) and
//! what the interpreter reads ([`crate::understand`]), so that what one says the other reads.
//!
//! - [`english`]: rules that need no knowledge base (articles, the case of nouns, names'
//!   articles, numbers, variants of spatial phrases, synonyms, gradable adjectives);
//! - [`phrases`]: how each property is said and read ([`phrases::PropertyWords`]), from the
//!   ontology's labels per language, English's defaults and the property's name.

pub mod english;
pub mod phrases;
