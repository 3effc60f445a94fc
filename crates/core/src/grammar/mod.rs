//! The one grammar of kbreg's English: what the realiser says ([`crate::reg`]'s texts) and
//! what the interpreter reads ([`crate::understand`]), so that what one says the other reads.
//!
//! - [`english`]: rules that need no knowledge base (articles, the case of nouns, names'
//!   articles, numbers, variants of spatial phrases, synonyms, gradable adjectives);
//! - [`phrases`]: how each property is said and read ([`phrases::PropertyWords`]), from the
//!   ontology's labels per language, English's defaults and the property's name;
//! - [`lexical`]: general English (WordNet): which strings are words, the synonyms of nouns
//!   and adjectives;
//! - [`nouns`]: the words of classes no label names, from their local names;
//! - [`unsayable`]: the properties a person never says, which REG leaves out by default.

pub(crate) mod english;
pub(crate) mod lexical;
pub(crate) mod nouns;
pub(crate) mod phrases;
pub(crate) mod unsayable;
