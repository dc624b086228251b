codegen_macros::robot! {
    robot Diff {
        params { b = 0.05 }
        wheels {
            right: fixed { alpha = -pi/2, beta = pi, l = b, radius = -0.02 },
            left: fixed { alpha = pi/2, beta = 0, l = b, radius = 0.02 },
        }
    }
}

fn main() {}
