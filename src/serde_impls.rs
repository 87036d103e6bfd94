//! Shared machinery of the `serde` feature.
//!
//! Every validating type serialises through a private mirror ("repr") of its defining
//! parameters and deserialises through the same mirror and the type's validating constructor,
//! so a document can never build an invalid value: the [`ParamError`](crate::ParamError) of
//! the constructor becomes the deserializer's error (its message names the field). Cached,
//! derived values (points, normalisation factors, `ωp`) are not serialised; the constructor
//! rebuilds them. The reprs reject unknown fields, and those of types with a library preset
//! take the preset's value for every missing field.
//!
//! The impls live beside each type (a `serde_impl` child module with access to the private
//! fields); this module only holds the macro that writes the two trait impls.

/// `Serialize` via `$repr::from(&value)` and `Deserialize` via `$repr::build()`, for a type
/// generic over one `T: Scalar`.
///
/// `$repr<T>` must implement `Serialize`/`Deserialize` (with the bounds `T: Serialize` /
/// `T: Deserialize<'de>`), `From<&$ty<T>>`, and have an inherent
/// `fn build(self) -> Result<$ty<T>, ParamError>`.
macro_rules! via_repr {
    ($ty:ident, $repr:ident) => {
        #[cfg_attr(docsrs, doc(cfg(feature = "serde")))]
        impl<T: $crate::scalar::Scalar + ::serde::Serialize> ::serde::Serialize for $ty<T> {
            fn serialize<S: ::serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
                ::serde::Serialize::serialize(&$repr::from(self), serializer)
            }
        }

        #[cfg_attr(docsrs, doc(cfg(feature = "serde")))]
        impl<'de, T: $crate::scalar::Scalar + ::serde::Deserialize<'de>> ::serde::Deserialize<'de>
            for $ty<T>
        {
            fn deserialize<D: ::serde::Deserializer<'de>>(
                deserializer: D,
            ) -> Result<Self, D::Error> {
                <$repr<T> as ::serde::Deserialize<'de>>::deserialize(deserializer)?
                    .build()
                    .map_err(<D::Error as ::serde::de::Error>::custom)
            }
        }
    };
}
pub(crate) use via_repr;

/// `#[serde(with = "crate::serde_impls::array")]` for an array `[T; N]` of a const-generic
/// length (serde's own impls cover the lengths 0 to 32 written out, not a generic `N`): a
/// tuple of `N` elements. Deserialising checks the length (an error, never a panic).
pub(crate) mod array {
    use core::fmt;
    use core::marker::PhantomData;

    use serde::de::{Deserializer, Error, SeqAccess, Visitor};
    use serde::ser::{SerializeTuple, Serializer};
    use serde::{Deserialize, Serialize};

    /// An array serialised as a tuple (the element of a nested array).
    #[derive(Clone, Copy)]
    pub(crate) struct Arr<T, const N: usize>(pub(crate) [T; N]);

    impl<T: Serialize, const N: usize> Serialize for Arr<T, N> {
        fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
            serialize(&self.0, s)
        }
    }

    impl<'de, T: Deserialize<'de> + Copy, const N: usize> Deserialize<'de> for Arr<T, N> {
        fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
            deserialize(d).map(Arr)
        }
    }

    pub(crate) fn serialize<S: Serializer, T: Serialize, const N: usize>(
        a: &[T; N],
        s: S,
    ) -> Result<S::Ok, S::Error> {
        let mut t = s.serialize_tuple(N)?;
        for x in a {
            t.serialize_element(x)?;
        }
        t.end()
    }

    struct ArrayVisitor<T, const N: usize>(PhantomData<T>);

    impl<'de, T: Deserialize<'de> + Copy, const N: usize> Visitor<'de> for ArrayVisitor<T, N> {
        type Value = [T; N];
        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(f, "an array of {N} elements")
        }
        fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<[T; N], A::Error> {
            let mut out: [Option<T>; N] = [None; N];
            for (i, slot) in out.iter_mut().enumerate() {
                *slot = Some(
                    seq.next_element()?
                        .ok_or_else(|| A::Error::invalid_length(i, &self))?,
                );
            }
            if seq.next_element::<serde::de::IgnoredAny>()?.is_some() {
                return Err(A::Error::invalid_length(N + 1, &self));
            }
            // Every slot is filled here; `N = 0` has no element to fill with.
            let Some(first) = out.first().copied().flatten() else {
                return Ok(core::array::from_fn(|_| unreachable!("an empty array")));
            };
            Ok(out.map(|x| x.unwrap_or(first)))
        }
    }

    pub(crate) fn deserialize<
        'de,
        D: Deserializer<'de>,
        T: Deserialize<'de> + Copy,
        const N: usize,
    >(
        d: D,
    ) -> Result<[T; N], D::Error> {
        d.deserialize_tuple(N, ArrayVisitor::<T, N>(PhantomData))
    }
}

/// `#[serde(with = "crate::serde_impls::array2")]` for `[[T; M]; N]` (const-generic
/// lengths): a tuple of `N` tuples of `M` elements.
pub(crate) mod array2 {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    use super::array::{self, Arr};

    pub(crate) fn serialize<S: Serializer, T: Serialize + Copy, const M: usize, const N: usize>(
        a: &[[T; M]; N],
        s: S,
    ) -> Result<S::Ok, S::Error> {
        array::serialize(&a.map(Arr), s)
    }

    pub(crate) fn deserialize<
        'de,
        D: Deserializer<'de>,
        T: Deserialize<'de> + Copy,
        const M: usize,
        const N: usize,
    >(
        d: D,
    ) -> Result<[[T; M]; N], D::Error> {
        array::deserialize::<D, Arr<T, M>, N>(d).map(|a| a.map(|r| r.0))
    }
}
