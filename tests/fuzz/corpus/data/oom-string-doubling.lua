local s = "x" for i = 1, 32 do s = s .. s end return { s = s }
