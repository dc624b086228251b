codegen_macros::robot! {
    robot Diff {
        params { r = 2 * b, b = r / 2 }
        wheels {
            right: fixed { alpha = -pi/2, beta = pi, l = b, radius = r },
            left: fixed { alpha = pi/2, beta = 0, l = b, radius = r },
        }
    }
}

fn main() {}
