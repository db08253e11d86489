# default affine-invariant Newton
