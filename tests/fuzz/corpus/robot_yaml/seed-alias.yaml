a: &a [1, 2]
b: *a
c: *zz
