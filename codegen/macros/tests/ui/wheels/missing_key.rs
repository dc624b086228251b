codegen_macros::robot! {
    robot Diff {
        params { r = 0.02, b = 0.05 }
        wheels {
            right: fixed { alpha = -pi/2, beta = pi, l = b, radius = r },
            left: fixed { alpha = pi/2, beta = 0, l = b },
        }
    }
}

fn main() {}
