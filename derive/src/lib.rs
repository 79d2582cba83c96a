//! `#[derive(Variables)]`: a struct's FMI variables declared once, as
//! attributes on its fields, and everything else generated from them: the
//! rows of the model description (in value-reference order) and get/set as
//! a plain `match` on the value reference.
//!
//! ```ignore
//! #[derive(Variables)]
//! #[variables(spec = GeneratorSpec)]        // optional: defaults the rows read
//! struct Model {
//!     #[var(V::real("k_g", "1", "...").parameter(50.0, "paper 001"))]
//!     k_g: f64,                              // the field itself
//!     #[var(ratio => V::real("G", ...))]     // a field of the field
//!     #[var(get v_brk, set set_v_brk => V::real("v_brk", ...))]
//!     gear: Transmission,                    // ... or its accessor methods
//!     #[flatten(MAXON)]                      // a component's own rows, in place
//!     gen: DcGenerator,
//! }
//! ```
//! A row's type (Real or Boolean) is that of its builder (`V::real`,
//! `V::boolean`). Rows may use `spec`, the component's defaults. The
//! generated code uses `crate::model::Variables`: the derive serves the
//! `ehsa` crate only.

use proc_macro::TokenStream;
use proc_macro2::TokenStream as Tokens;
use quote::{format_ident, quote};
use syn::parse::{Parse, ParseStream};
use syn::punctuated::Punctuated;
use syn::{parse_macro_input, Data, DeriveInput, Expr, Fields, Ident, Token, Type};

#[proc_macro_derive(Variables, attributes(var, flatten, variables))]
pub fn derive_variables(input: TokenStream) -> TokenStream {
    let input = parse_macro_input!(input as DeriveInput);
    expand(&input).unwrap_or_else(syn::Error::into_compile_error).into()
}

#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Real,
    Boolean,
}

/// How a row reaches its value.
enum Access {
    /// `self.field.sub.path`
    Place(Tokens),
    /// `self.field.get()` and `self.field.set(x)`
    Methods { get: Tokens, set: Tokens },
}

/// One declared row, or a flattened component.
enum Item {
    Row { kind: Kind, access: Access, meta: Expr },
    Flatten { field: Ident, ty: Type, spec: Tokens },
}

/// `a.b.c` after the field.
fn parse_path(input: ParseStream) -> syn::Result<Tokens> {
    let parts = Punctuated::<Ident, Token![.]>::parse_separated_nonempty(input)?;
    Ok(quote!(#parts))
}

/// The inside of `#[var(...)]` on field `field`.
struct VarAttr {
    access: Option<Access>,
    meta: Expr,
}

impl Parse for VarAttr {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let fork = input.fork();
        let access = if fork.peek(Ident) && fork.parse::<Ident>()? == "get" && !fork.peek(Token![::]) {
            input.parse::<Ident>()?;
            let get = parse_path(input)?;
            input.parse::<Token![,]>()?;
            let set_kw: Ident = input.parse()?;
            if set_kw != "set" {
                return Err(syn::Error::new(set_kw.span(), "expected `set <method>` after `get <method>,`"));
            }
            let set = parse_path(input)?;
            input.parse::<Token![=>]>()?;
            Some(Access::Methods { get, set })
        } else if has_arrow(input) {
            let path = parse_path(input)?;
            input.parse::<Token![=>]>()?;
            Some(Access::Place(path))
        } else {
            None
        };
        Ok(VarAttr { access, meta: input.parse()? })
    }
}

/// Whether `path =>` starts the input (a sub-field row).
fn has_arrow(input: ParseStream) -> bool {
    let fork = input.fork();
    parse_path(&fork).is_ok() && fork.peek(Token![=>])
}

/// `V::real(..)` or `V::boolean(..)` at the root of a builder chain.
fn kind_of(meta: &Expr) -> syn::Result<Kind> {
    let builder = match meta {
        Expr::MethodCall(m) => return kind_of(&m.receiver),
        Expr::Paren(p) => return kind_of(&p.expr),
        Expr::Call(call) => match &*call.func {
            Expr::Path(p) => p.path.segments.last().map(|s| s.ident.to_string()),
            _ => None,
        },
        _ => None,
    };
    match builder.as_deref() {
        Some("real") => Ok(Kind::Real),
        Some("boolean") => Ok(Kind::Boolean),
        _ => Err(syn::Error::new_spanned(meta, "a row is built by V::real(..) or V::boolean(..)")),
    }
}

fn items(input: &DeriveInput) -> syn::Result<Vec<Item>> {
    let Data::Struct(data) = &input.data else {
        return Err(syn::Error::new_spanned(input, "Variables is derived for structs"));
    };
    let Fields::Named(fields) = &data.fields else {
        return Err(syn::Error::new_spanned(input, "Variables needs named fields"));
    };
    let mut items = Vec::new();
    for field in &fields.named {
        let name = field.ident.clone().expect("named");
        for attr in &field.attrs {
            if attr.path().is_ident("var") {
                let VarAttr { access, meta } = attr.parse_args()?;
                let access = match access {
                    None => Access::Place(quote!(#name)),
                    Some(Access::Place(sub)) => Access::Place(quote!(#name.#sub)),
                    Some(Access::Methods { get, set }) => Access::Methods { get: quote!(#name.#get), set: quote!(#name.#set) },
                };
                items.push(Item::Row { kind: kind_of(&meta)?, access, meta });
            } else if attr.path().is_ident("flatten") {
                let spec = match &attr.meta {
                    syn::Meta::Path(_) => quote!(()),
                    _ => attr.parse_args::<Expr>().map(|e| quote!(#e))?,
                };
                items.push(Item::Flatten { field: name.clone(), ty: field.ty.clone(), spec });
            }
        }
    }
    Ok(items)
}

/// `#[variables(spec = Type)]`, else `()`.
fn spec_type(input: &DeriveInput) -> syn::Result<Tokens> {
    for attr in &input.attrs {
        if attr.path().is_ident("variables") {
            let mut spec = None;
            attr.parse_nested_meta(|m| {
                if m.path.is_ident("spec") {
                    let ty: Type = m.value()?.parse()?;
                    spec = Some(quote!(#ty));
                    Ok(())
                } else {
                    Err(m.error("expected `spec = Type`"))
                }
            })?;
            return Ok(spec.unwrap_or(quote!(())));
        }
    }
    Ok(quote!(()))
}

fn expand(input: &DeriveInput) -> syn::Result<Tokens> {
    let items = items(input)?;
    let spec = spec_type(input)?;
    let name = &input.ident;
    let trait_ = quote!(crate::model::Variables);

    // The first value reference of each item, as associated constants of
    // the struct (match patterns must be constants, and a component's size
    // is its own); the last one is the count.
    let idents: Vec<Ident> = (0..=items.len()).map(|k| format_ident!("__VR_START_{}", k)).collect();
    let starts: Vec<Tokens> = idents.iter().map(|id| quote!(Self::#id)).collect();
    let sizes: Vec<Tokens> = items
        .iter()
        .map(|item| match item {
            Item::Row { .. } => quote!(1),
            Item::Flatten { ty, .. } => quote!(<#ty as #trait_>::COUNT),
        })
        .collect();
    let first = &idents[0];
    let mut consts = vec![quote!(const #first: u32 = 0;)];
    for (k, size) in sizes.iter().enumerate() {
        let (start, next) = (&starts[k], &idents[k + 1]);
        consts.push(quote!(const #next: u32 = #start + #size;));
    }
    let count = starts.last().expect("the first start at least");

    let rows = items.iter().map(|item| match item {
        Item::Row { meta, .. } => quote!(out.push(#meta);),
        Item::Flatten { ty, spec, .. } => quote!(<#ty as #trait_>::rows(&#spec, out);),
    });

    let arms = |kind: Kind, get: bool| -> Vec<Tokens> {
        items
            .iter()
            .zip(starts.windows(2))
            .filter_map(|(item, pair)| {
                let start = &pair[0];
                match item {
                    Item::Row { kind: k, access, .. } if *k == kind => Some(match (access, get) {
                        (Access::Place(p), true) => quote!(#start => Some(self.#p),),
                        (Access::Place(p), false) => quote!(#start => self.#p = x,),
                        (Access::Methods { get, .. }, true) => quote!(#start => Some(self.#get()),),
                        (Access::Methods { set, .. }, false) => quote!(#start => self.#set(x),),
                    }),
                    Item::Row { .. } => None,
                    Item::Flatten { field, .. } => {
                        let next = &pair[1];
                        let range = quote!(#start..#next);
                        Some(match (kind, get) {
                            (Kind::Real, true) => quote!(vr @ #range => self.#field.get_real(vr - #start),),
                            (Kind::Real, false) => quote!(vr @ #range => return self.#field.set_real(vr - #start, x),),
                            (Kind::Boolean, true) => quote!(vr @ #range => self.#field.get_boolean(vr - #start),),
                            (Kind::Boolean, false) => quote!(vr @ #range => return self.#field.set_boolean(vr - #start, x),),
                        })
                    }
                }
            })
            .collect()
    };
    let (get_real, set_real) = (arms(Kind::Real, true), arms(Kind::Real, false));
    let (get_bool, set_bool) = (arms(Kind::Boolean, true), arms(Kind::Boolean, false));

    Ok(quote! {
        #[doc(hidden)]
        #[allow(dead_code)]
        impl #name {
            #(#consts)*
        }

        impl #trait_ for #name {
            type Spec = #spec;
            const COUNT: u32 = #count;

            fn rows(spec: &Self::Spec, out: &mut ::std::vec::Vec<::model_description::Variable>) {
                let _ = spec;
                #(#rows)*
            }

            #[allow(unreachable_patterns)]
            fn get_real(&self, vr: u32) -> ::core::option::Option<f64> {
                match vr {
                    #(#get_real)*
                    _ => None,
                }
            }

            #[allow(unreachable_patterns, unreachable_code)]
            fn set_real(&mut self, vr: u32, x: f64) -> bool {
                match vr {
                    #(#set_real)*
                    _ => return false,
                }
                true
            }

            #[allow(unreachable_patterns)]
            fn get_boolean(&self, vr: u32) -> ::core::option::Option<bool> {
                match vr {
                    #(#get_bool)*
                    _ => None,
                }
            }

            #[allow(unreachable_patterns, unreachable_code, unused_variables)]
            fn set_boolean(&mut self, vr: u32, x: bool) -> bool {
                match vr {
                    #(#set_bool)*
                    _ => return false,
                }
                true
            }
        }
    })
}
